// The pipeline with the simulator's own depth camera (tabv::sim::DepthCamera ray-casting a
// World): pillars land where the world file puts them, stay when out of view, cells seen free
// again are cleared (by rays ending behind them or with no return), too-near pixels clear nothing,
// the floor never becomes an obstacle, and bad clouds never reach the map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "tabv/mapping/cloud_filter.hpp"
#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/mapper.hpp"
#include "tabv/sim/sensors.hpp"
#include "tabv/sim/world.hpp"

namespace tabv::mapping {
namespace {

using sim::Obstacle;
using sim::World;

constexpr std::int64_t kFrameNs = 66'666'667;  // 15 Hz

// Every no-return pixel in every cloud (no_return_pixel_stride 1), for the tests of the rays' geometry.
MappingParams every_no_return_pixel() {
  MappingParams p;
  p.no_return_pixel_stride = 1;
  return p;
}

struct Rig {
  explicit Rig(MappingParams p = {}, sim::DepthCameraParams cam = {}) : params(p), camera(cam, 7), mapper(p) {}
  MappingParams params;
  sim::DepthCamera camera;
  Mapper mapper;
  sim::DepthFrame frame;
  std::int64_t t_ns = 1'000'000'000;

  // Body pose -> odometry at t and t + 5 ms, the frame at t -> the mapper.
  CloudReport see(const World& world, const Eigen::Vector3d& p_WB, double yaw, double pitch = 0.0) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
    t_ns += kFrameNs;
    mapper.add_pose({t_ns - 5'000'000, p_WB, q});
    mapper.add_pose({t_ns + 5'000'000, p_WB, q});
    camera.render(world, p_WB, q, t_ns, &frame);
    return mapper.insert_cloud(t_ns, frame.world_frame ? "world" : "camera", frame.xyz.data(), frame.xyz.size(),
                               static_cast<std::uint32_t>(frame.width), static_cast<std::uint32_t>(frame.height));
  }
};

World world_of(std::vector<Obstacle> obstacles) { return World(sim::WorldInfo{}, std::move(obstacles)); }

// Occupied voxels within `margin` of the obstacles' surfaces, and those farther away.
struct Placement {
  std::size_t near = 0, far = 0, below_floor_tolerance = 0;
};
Placement placement(const OccupancyMap& map, const World& world, double margin, double floor_z) {
  Placement out;
  for (const Eigen::Vector3d& c : map.occupied_voxels()) {
    const double d = world.signed_distance(c);
    (d <= margin ? out.near : out.far)++;
    if (c.z() < floor_z) ++out.below_floor_tolerance;
  }
  return out;
}

const Eigen::Vector3d kStart(0.0, 0.0, 0.15);  // body origin of the vehicle standing on its wheels

TEST(Mapper, PillarSeenByTheSimulatedCameraIsMappedWhereItStands) {
  const Obstacle pillar = Obstacle::cylinder({3.0, 0.4}, 0.3, 2.0);
  const World world = world_of({pillar});
  Rig rig;
  const CloudReport r = rig.see(world, kStart, 0.0);
  ASSERT_TRUE(r.inserted()) << r.message;
  EXPECT_EQ(r.points_in, 160u * 120u);
  EXPECT_GT(r.points_kept, 100u);
  EXPECT_GT(r.points_ground, 1000u);
  const Placement pl = placement(rig.mapper.map(), world, 0.5 * std::sqrt(3.0) * 0.1 + 0.01, 0.1);
  EXPECT_GT(pl.near, 100u);
  EXPECT_EQ(pl.far, 0u);  // nothing where the world has nothing
  EXPECT_EQ(pl.below_floor_tolerance, 0u);
  // The face towards the camera, at several heights; the air in front of it is free.
  for (double z : {0.3, 0.8, 1.3}) {
    EXPECT_EQ(rig.mapper.map().state({3.0 - 0.3 + 0.04, 0.4, z}), CellState::kOccupied) << "z " << z;
    EXPECT_EQ(rig.mapper.map().state({2.0, 0.4, z}), CellState::kFree) << "z " << z;
  }
  EXPECT_EQ(rig.mapper.map().state({4.5, 0.4, 0.8}), CellState::kUnknown);  // behind the pillar
}

TEST(Mapper, DrivingPastKeepsThePillarAndNeverMapsTheFloor) {
  const Obstacle pillar = Obstacle::box({4.0, 1.0}, {0.8, 0.8}, 1.2, 0.3);
  const World world = world_of({pillar});
  sim::DepthCameraParams cam;
  cam.depth_noise_coeff_per_m = 0.002;  // stereo-like noise: 1.3 cm at 8 m... 13 cm at 8 m
  Rig rig(MappingParams{}, cam);
  std::size_t seen_occupied = 0;
  for (int i = 0; i <= 90; ++i) {  // 1 m/s along x for 6 s: the pillar passes on the left
    const double x = i / 15.0;
    const double pitch = 0.08 * std::sin(2.0 * x);  // the body pitches as it accelerates and brakes
    const CloudReport r = rig.see(world, {x, 0.0, 0.15}, 0.0, pitch);
    ASSERT_TRUE(r.inserted()) << r.message;
    if (i == 30) seen_occupied = rig.mapper.map().occupied_voxels().size();
  }
  const Placement pl = placement(rig.mapper.map(), world, 0.2, 0.1);
  EXPECT_EQ(pl.below_floor_tolerance, 0u);
  EXPECT_GT(seen_occupied, 50u);
  EXPECT_GE(pl.near, seen_occupied * 9 / 10);  // still there once behind the vehicle
  EXPECT_LE(pl.far, pl.near / 50);             // noise: a few stray voxels at most
  EXPECT_EQ(rig.mapper.map().state({4.0 - 0.45, 1.0, 0.6}), CellState::kOccupied);
}

TEST(Mapper, FloorNeverBecomesAnObstacleOnFlatGround) {
  sim::DepthCameraParams cam;
  cam.depth_noise_coeff_per_m = 0.003;
  Rig rig(MappingParams{}, cam);
  const World flat;
  for (int i = 0; i < 120; ++i) {
    const double t = i / 15.0;
    // Driving in an arc with pitch and roll wobble, the body bouncing by 2 cm on the wheels.
    const Eigen::Vector3d p(1.5 * t, 0.3 * t * t, 0.15 + 0.02 * std::sin(5 * t));
    const CloudReport r = rig.see(flat, p, 0.4 * t, 0.1 * std::sin(3 * t));
    ASSERT_TRUE(r.inserted()) << r.message;
    EXPECT_GT(r.points_ground, 5000u);
  }
  EXPECT_EQ(rig.mapper.map().occupied_voxels().size(), 0u);
  EXPECT_GT(rig.mapper.map().known_volume_m3(), 20.0);
}

TEST(Mapper, CellSeenFreeAfterBeingOccupiedIsCleared) {
  // Clearing by rays that end on something behind: the wall is tall enough that every ray
  // through the pillar ends on it (NoReturnClearsTheCellOfAnObstacleGone: rays with no return).
  const Obstacle wall = Obstacle::box({6.0, 0.0}, {0.2, 12.0}, 5.0);
  const World with_pillar = world_of({Obstacle::cylinder({3.0, 0.0}, 0.3, 2.0), wall});
  const World without = world_of({wall});
  Rig rig;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(rig.see(with_pillar, kStart, 0.0).inserted());
  const Eigen::Vector3d front(3.0 - 0.3 + 0.04, 0.0, 0.8);
  ASSERT_EQ(rig.mapper.map().state(front), CellState::kOccupied);
  // The pillar is gone: rays to the wall behind it pass through its cells. With the clamping at
  // 0.97 and misses of 0.4, ten passes bring the cell below 0.5.
  int frames = 0;
  while (rig.mapper.map().state(front) == CellState::kOccupied && frames < 30) {
    ASSERT_TRUE(rig.see(without, kStart, 0.0).inserted());
    ++frames;
  }
  EXPECT_EQ(rig.mapper.map().state(front), CellState::kFree);
  EXPECT_LE(frames, 12);
  EXPECT_EQ(placement(rig.mapper.map(), without, 0.1, 0.1).far, 0u);
}

TEST(Mapper, CameraFrameCloudGivesTheSameMapAsAWorldFrameCloud) {
  // Off the voxel lattice: a face on a voxel boundary would flip voxels on float rounding.
  const World world = world_of({Obstacle::cylinder({3.04, 0.43}, 0.3, 2.0), Obstacle::box({4.03, -1.17}, {1, 1}, 1.0)});
  sim::DepthCameraParams in_c;
  in_c.points_in_world_frame = false;
  in_c.tilt_down_rad = 0.2;
  sim::DepthCameraParams in_w = in_c;
  in_w.points_in_world_frame = true;
  MappingParams p;
  p.camera_tilt_down_rad = 0.2;
  Rig a(p, in_c), b(p, in_w);
  const Eigen::Vector3d pose(0.3, -0.2, 1.0);
  ASSERT_TRUE(a.see(world, pose, 0.1, 0.05).inserted());
  ASSERT_TRUE(b.see(world, pose, 0.1, 0.05).inserted());
  const auto va = a.mapper.map().occupied_voxels();
  std::size_t common = 0;
  for (const auto& c : va) common += b.mapper.map().state(c) == CellState::kOccupied ? 1 : 0;
  EXPECT_GT(va.size(), 100u);
  EXPECT_GE(common, va.size() * 97 / 100);
  EXPECT_EQ(placement(a.mapper.map(), world, 0.1, 0.1).far, 0u);
}

// The map through the occupancy message's binary and into the ESDF: in front of the pillar the
// field agrees with the world's analytic distance.
TEST(Mapper, EsdfFromTheMappedOctreeAgreesWithTheWorldInFrontOfThePillar) {
  const World world = world_of({Obstacle::box({3.0, 0.0}, {1.0, 1.0}, 2.0)});
  Rig rig;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(rig.see(world, {0.0, 0.0, 1.0}, 0.0).inserted());
  const std::vector<std::uint8_t> bytes = rig.mapper.map().to_binary();
  ASSERT_FALSE(bytes.empty());
  const OccupancyMap copy =
      OccupancyMap::from_binary(bytes.data(), bytes.size(), OccupancyMapOptions::from(rig.params));
  OccupancyGrid grid = OccupancyGrid::aligned({-1, -3, 0}, {6, 3, 2.5}, 0.1);
  copy.rasterise(&grid);
  EXPECT_GT(grid.count(CellState::kOccupied), 100u);
  EXPECT_GT(grid.count(CellState::kFree), 10000u);
  Esdf esdf;
  esdf.build(grid);
  for (double x : {1.0, 1.5, 2.0, 2.3}) {
    for (double z : {0.6, 1.0, 1.4}) {
      const Eigen::Vector3d p(x, 0.1, z);
      Eigen::Vector3d g;
      const double d = esdf.distance_and_gradient(p, &g);
      EXPECT_NEAR(d, world.signed_distance(p), 0.15) << p.transpose();
      EXPECT_GT(-g.x(), 0.9 * g.norm()) << p.transpose();  // pointing away from the face at x = 2.5
    }
  }
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  EXPECT_THROW(OccupancyMap::from_binary(junk, sizeof junk, OccupancyMapOptions::from(rig.params)), std::runtime_error);
}

// Bad input is dropped (or filtered) with a status naming the problem, never inserted.
TEST(Mapper, BadCloudsAreDroppedWithAReasonAndNeverInserted) {
  MappingParams p;
  p.max_points = 30000;
  Rig rig(p);
  const World world = world_of({Obstacle::cylinder({3.0, 0.0}, 0.3, 2.0)});
  ASSERT_TRUE(rig.see(world, kStart, 0.0).inserted());
  const std::size_t leaves = rig.mapper.map().leaf_count();
  const auto bytes = rig.mapper.map().to_binary();
  Mapper& m = rig.mapper;
  const std::int64_t t = rig.t_ns + kFrameNs;
  m.add_pose({t - 5'000'000, kStart, Eigen::Quaterniond::Identity()});
  m.add_pose({t + 5'000'000, kStart, Eigen::Quaterniond::Identity()});
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();

  std::vector<float> all_nan(3 * 100, nan);
  CloudReport r = m.insert_cloud(t, "world", all_nan.data(), all_nan.size(), 100, 1);
  EXPECT_EQ(r.status, CloudStatus::kNoValidPoints);
  EXPECT_NE(r.message.find("100 no measurement (NaN)"), std::string::npos) << r.message;

  // Only +Inf in all three coordinates is a no-return pixel; -Inf, Inf in some coordinates and
  // Inf mixed with NaN are malformed.
  std::vector<float> infs = {inf, 0, 1, 2, -inf, 1, 0, 0, inf, -inf, -inf, -inf, inf, inf, nan, nan, inf, nan};
  r = m.insert_cloud(t, "world", infs.data(), infs.size(), 6, 1);
  EXPECT_EQ(r.status, CloudStatus::kNoValidPoints);
  EXPECT_NE(r.message.find("6 malformed"), std::string::npos) << r.message;
  EXPECT_EQ(r.points_invalid, 6u);

  // +Inf pixels of a cloud that is not the camera's 160 x 120 image: their rays are unknown.
  std::vector<float> sky(3 * 100, inf);
  r = m.insert_cloud(t, "world", sky.data(), sky.size(), 100, 1);
  EXPECT_EQ(r.status, CloudStatus::kNoValidPoints);
  EXPECT_EQ(r.points_no_return_unused, 100u);
  EXPECT_TRUE(r.camera_model_mismatch);
  EXPECT_NE(r.message.find("100 no-return (+Inf) pixels not used: the cloud is 100 x 1, the camera"), std::string::npos)
      << r.message;

  r = m.insert_cloud(t, "world", nullptr, 0, 0, 0);
  EXPECT_EQ(r.status, CloudStatus::kEmpty);
  std::vector<float> big(3 * 40000, 1.0f);
  r = m.insert_cloud(t, "world", big.data(), big.size(), 200, 200);
  EXPECT_EQ(r.status, CloudStatus::kOversized);
  EXPECT_NE(r.message.find("max_points 30000"), std::string::npos) << r.message;
  std::vector<float> odd(3 * 10, 1.0f);
  r = m.insert_cloud(t, "world", odd.data(), odd.size(), 4, 3);
  EXPECT_EQ(r.status, CloudStatus::kMalformed);
  EXPECT_NE(r.message.find("4 x 3"), std::string::npos) << r.message;
  r = m.insert_cloud(t, "base_link", odd.data(), odd.size(), 10, 1);
  EXPECT_EQ(r.status, CloudStatus::kUnknownFrame);
  EXPECT_NE(r.message.find("'base_link'"), std::string::npos);
  r = m.insert_cloud(t + 2'000'000'000, "world", odd.data(), odd.size(), 10, 1);
  EXPECT_EQ(r.status, CloudStatus::kNoPose);
  EXPECT_NE(r.message.find("pose_tolerance_s"), std::string::npos) << r.message;
  r = m.insert_cloud(rig.t_ns, "world", odd.data(), odd.size(), 10, 1);  // the stamp already inserted
  EXPECT_EQ(r.status, CloudStatus::kOutOfOrder);
  r = m.insert_cloud(rig.t_ns - kFrameNs, "world", odd.data(), odd.size(), 10, 1);
  EXPECT_EQ(r.status, CloudStatus::kOutOfOrder);
  EXPECT_EQ(m.clouds_dropped(), 10u);
  EXPECT_EQ(m.map().leaf_count(), leaves);
  EXPECT_EQ(m.map().to_binary(), bytes);  // the map is untouched

  // A real frame with some points broken: those are filtered and counted, the rest inserted. A
  // pixel is malformed unless all three coordinates are finite, all NaN or all +Inf.
  rig.camera.render(world, kStart, Eigen::Quaterniond::Identity(), t, &rig.frame);
  std::size_t malformed = 0;
  for (int i = 0; i < 500; ++i) {
    float* q = &rig.frame.xyz[static_cast<std::size_t>(3 * (i * 37))];
    q[i % 3] = i % 2 ? inf : nan;
    const bool finite = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]);
    const bool nans = std::isnan(q[0]) && std::isnan(q[1]) && std::isnan(q[2]);
    const bool infs3 = q[0] == inf && q[1] == inf && q[2] == inf;
    malformed += finite || nans || infs3 ? 0 : 1;
  }
  ASSERT_GT(malformed, 250u);
  r = m.insert_cloud(t, "world", rig.frame.xyz.data(), rig.frame.xyz.size(), 160, 120);
  EXPECT_TRUE(r.inserted());
  EXPECT_EQ(r.points_invalid, malformed);
  EXPECT_NE(r.message.find(std::to_string(malformed) + " malformed points (-Inf, partial Inf/NaN) filtered out"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(placement(m.map(), world, 0.1, 0.1).far, 0u);
}

// ---- no return (+Inf pixels) ---------------------------------------------------------------------

// An obstacle that is gone leaves open space behind it: the pixels through it have no return,
// and their rays clear its cells (OctoMap's maxrange). With no_return_range_m 0 (such pixels
// ignored, the old behaviour) the same frames leave it in the map.
TEST(Mapper, NoReturnClearsTheCellOfAnObstacleGone) {
  const World with_pillar = world_of({Obstacle::cylinder({3.0, 0.0}, 0.3, 2.0)});
  const World without;  // nothing behind: above the horizon the camera sees nothing
  const Eigen::Vector3d front(3.0 - 0.3 + 0.04, 0.0, 0.8);
  for (double no_return_range_m : {8.0, 0.0}) {
    MappingParams p;
    p.no_return_range_m = no_return_range_m;
    Rig rig(p);
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(rig.see(with_pillar, kStart, 0.0).inserted());
    ASSERT_EQ(rig.mapper.map().state(front), CellState::kOccupied);
    // The face towards the camera at several heights, all above the camera (rays that rise).
    const auto any_occupied = [&rig, &front] {
      for (double z : {0.3, 0.8, 1.3, 1.8}) {
        if (rig.mapper.map().state({front.x(), front.y(), z}) == CellState::kOccupied) return true;
      }
      return false;
    };
    int frames = 0;
    while (any_occupied() && frames < 30) {
      const CloudReport r = rig.see(without, kStart, 0.0);
      ASSERT_TRUE(r.inserted()) << r.message;
      EXPECT_TRUE(r.message.empty()) << r.message;
      ++frames;
    }
    if (no_return_range_m > 0.0) {
      // 0.97 clamped, misses of 0.4: ten passes bring a cell below 0.5.
      EXPECT_FALSE(any_occupied());
      EXPECT_EQ(rig.mapper.map().state(front), CellState::kFree);
      EXPECT_LE(frames, 12);
      EXPECT_EQ(rig.mapper.map().state({5.0, 0.0, 1.0}), CellState::kFree);  // beyond the pillar, in the open
    } else {
      EXPECT_EQ(rig.mapper.map().state(front), CellState::kOccupied);
      EXPECT_EQ(rig.mapper.map().state({5.0, 0.0, 1.0}), CellState::kUnknown);
    }
  }
}

// The vehicle comes up to a wall until it is nearer than the camera's min depth: the pixels on
// it are NaN (no measurement) and must not clear the wall's cells right in front of the camera,
// while the open side of the view (+Inf) is used. The same frames with those NaN pixels taken as
// no return (what clearing on NaN would do) erase them: the distinction is what keeps the wall.
TEST(Mapper, TooNearPixelsNeverClearTheCellInFrontOfTheCamera) {
  // Wall face at x = 3.03 for y <= 0.53. The camera at y = 0.45, z = 0.55 sees it, except for the
  // pixels that pass its edge before it (image right is -y_W: the left of the image). Those leave
  // the voxel column y in [0.4, 0.5] before x = 3.0, so no ray with a return or a no-return passes
  // the voxel in front of the camera: only the NaN pixels look through it.
  const World world = world_of({Obstacle::box({3.13, -9.47}, {0.2, 20.0}, 3.0)});
  const Eigen::Vector3d far_B(1.0, 0.45, 0.55), near_B(2.83, 0.45, 0.55);  // camera 1.93 m, 0.1 m from the face
  // The voxels in front of the camera at the near pose (the view is 0.1 m wide at the face).
  const std::vector<Eigen::Vector3d> cells = {{3.05, 0.45, 0.55}, {3.05, 0.35, 0.55}};
  const float inf = std::numeric_limits<float>::infinity();
  for (bool nan_as_no_return : {false, true}) {
    Rig rig(every_no_return_pixel());
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(rig.see(world, far_B, 0.0).inserted());
    std::vector<double> before;
    for (const Eigen::Vector3d& c : cells) {
      ASSERT_EQ(rig.mapper.map().state(c), CellState::kOccupied) << c.transpose();
      before.push_back(rig.mapper.map().probability(c));
    }
    for (int i = 0; i < 20; ++i) {
      rig.t_ns += kFrameNs;
      const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      rig.mapper.add_pose({rig.t_ns - 5'000'000, near_B, q});
      rig.mapper.add_pose({rig.t_ns + 5'000'000, near_B, q});
      rig.camera.render(world, near_B, q, rig.t_ns, &rig.frame);
      std::size_t nan_pixels = 0;
      for (std::size_t k = 0; k < rig.frame.xyz.size(); k += 3) {
        if (!std::isnan(rig.frame.xyz[k])) continue;
        ++nan_pixels;
        if (nan_as_no_return) rig.frame.xyz[k] = rig.frame.xyz[k + 1] = rig.frame.xyz[k + 2] = inf;
      }
      ASSERT_GT(nan_pixels, 160u * 120u / 2);  // the wall fills most of the view, too near
      const CloudReport r =
          rig.mapper.insert_cloud(rig.t_ns, "world", rig.frame.xyz.data(), rig.frame.xyz.size(), 160, 120);
      ASSERT_TRUE(r.inserted()) << r.message;
      if (!nan_as_no_return) {
        ASSERT_GT(r.points_no_return, 500u);  // the open side of the view
        ASSERT_EQ(r.points_no_measurement, nan_pixels);
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (nan_as_no_return) {
        EXPECT_EQ(rig.mapper.map().state(cells[i]), CellState::kFree) << cells[i].transpose();
      } else {
        EXPECT_EQ(rig.mapper.map().probability(cells[i]), before[i]) << cells[i].transpose();  // untouched
      }
    }
  }
}

// Along directions chosen inside the field of view (not from the camera model), an empty view
// is free up to min(no_return_range_m, max_range_m) and unknown beyond.
TEST(Mapper, NoReturnRayIsClearedOnlyUpToItsRange) {
  sim::DepthCameraParams cam;
  cam.see_ground = false;
  const Eigen::Vector3d p_WB(0.03, 0.04, 1.02);          // off the voxel faces
  const Eigen::Vector3d p_WC = p_WB + cam.position_B_m;  // level, yaw 0
  std::vector<Eigen::Vector3d> dirs;
  for (double az : {0.0, 0.6, -0.7}) {      // 87 deg horizontal field: |az| < 0.76
    for (double el : {0.0, 0.35, -0.35}) {  // 58 deg vertical field: tan(el) / cos(az) < 0.55
      dirs.push_back(Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)));
    }
  }
  struct Case {
    double no_return_range_m, max_range_m, cleared_m;
  };
  for (const Case c : {Case{3.0, 8.0, 3.0}, Case{8.0, 2.0, 2.0}, Case{5.0, 5.0, 5.0}}) {
    MappingParams p = every_no_return_pixel();
    p.no_return_range_m = c.no_return_range_m;
    p.max_range_m = c.max_range_m;
    Rig rig(p, cam);
    const CloudReport r = rig.see(World(), p_WB, 0.0);
    ASSERT_TRUE(r.inserted()) << r.message;
    EXPECT_EQ(r.points_no_return, 160u * 120u);
    EXPECT_EQ(r.hits_kept, 0u);
    for (const Eigen::Vector3d& d : dirs) {
      for (double s : {0.5, 0.8}) {
        EXPECT_EQ(rig.mapper.map().state(p_WC + s * c.cleared_m * d), CellState::kFree)
            << "range " << s * c.cleared_m << " along " << d.transpose();
      }
      EXPECT_EQ(rig.mapper.map().state(p_WC + (c.cleared_m - 0.25) * d), CellState::kFree) << d.transpose();
      for (double beyond : {0.25, 1.0}) {
        EXPECT_EQ(rig.mapper.map().state(p_WC + (c.cleared_m + beyond) * d), CellState::kUnknown)
            << "range " << c.cleared_m + beyond << " along " << d.transpose();
      }
    }
    EXPECT_EQ(rig.mapper.map().state(p_WC - 1.0 * Eigen::Vector3d::UnitX()), CellState::kUnknown);  // behind
  }
  // Off: such pixels carry nothing, and a frame of only those is dropped.
  MappingParams off;
  off.no_return_range_m = 0.0;
  Rig rig(off, cam);
  const CloudReport r = rig.see(World(), p_WB, 0.0);
  EXPECT_EQ(r.status, CloudStatus::kNoValidPoints);
  EXPECT_EQ(r.points_no_return_unused, 160u * 120u);
  EXPECT_TRUE(r.message.find("not used: the cloud") == std::string::npos) << r.message;  // off is no mismatch
}

// The filter's free ray of each +Inf pixel is the ray the camera cast through that pixel: the
// directions to a wall's hits, then the same pixels with the wall gone (both output frames, a
// tilted camera, a rolled and pitched body; T_WC from the mapper's pose and mount).
TEST(CloudFilter, NoReturnPixelsBecomeTheCamerasRays) {
  for (bool world_frame : {true, false}) {
    sim::DepthCameraParams cam;
    cam.see_ground = false;
    cam.tilt_down_rad = 0.25;
    cam.position_B_m = Eigen::Vector3d(0.1, 0.05, 0.02);
    cam.points_in_world_frame = world_frame;
    sim::DepthCamera camera(cam, 1);
    MappingParams p = every_no_return_pixel();
    p.camera_tilt_down_rad = cam.tilt_down_rad;
    p.camera_position_B_m = {0.1, 0.05, 0.02};
    p.downsample_leaf_m = 0.01;  // below the 5 m rays' end spacing (>= 0.04 m): no two merge
    p.no_return_range_m = 5.0;
    CloudFilter filter(p);
    const Eigen::Vector3d p_WB(0.3, -0.2, 8.0);
    const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
    // The mapper's camera pose: body pose times its mount (mapper.cpp).
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
    T_WB.linear() = q_WB.toRotationMatrix();
    T_WB.translation() = p_WB;
    Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
    T_BC.linear() = sim::optical_rotation_BC(p.camera_tilt_down_rad);
    T_BC.translation() = cam.position_B_m;
    const Eigen::Isometry3d T_WC = T_WB * T_BC;

    const World wall = world_of({Obstacle::box({3.0, 0.0}, {0.2, 40.0}, 30.0)});  // face at x = 2.9
    sim::DepthFrame f;
    camera.render(wall, p_WB, q_WB, 0, &f);
    ASSERT_EQ(f.valid_points, 160 * 120);
    std::vector<Eigen::Vector3d> expected;  // the end of each pixel's 5 m ray, from the hit direction
    for (int k = 0; k < 160 * 120; ++k) {
      const float* q = &f.xyz[3 * static_cast<std::size_t>(k)];
      Eigen::Vector3d hit_W(q[0], q[1], q[2]);
      if (!world_frame) hit_W = T_WC * hit_W;
      expected.push_back(T_WC.translation() + 5.0 * (hit_W - T_WC.translation()).normalized());
    }
    camera.render(World(), p_WB, q_WB, 0, &f);  // the wall gone
    ASSERT_EQ(f.no_return_points, 160 * 120);
    FilteredCloud out;
    filter.filter(f.xyz.data(), 160 * 120, 160, 120, world_frame, T_WC, &out);
    EXPECT_EQ(out.no_return, 160u * 120u);
    EXPECT_TRUE(out.hits_W.empty());
    ASSERT_EQ(out.free_rays_W.size(), expected.size());
    // Match by a spatial hash of the expected ends (the voxel grid reorders its output).
    const double cell = 0.02;
    const auto key = [cell](const Eigen::Vector3d& x) {
      const Eigen::Vector3i c = (x / cell).array().floor().cast<int>();
      return (static_cast<std::int64_t>(c.x() + 1000) << 40) | (static_cast<std::int64_t>(c.y() + 1000) << 20) |
             static_cast<std::int64_t>(c.z() + 1000);
    };
    std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets;
    for (std::size_t i = 0; i < expected.size(); ++i) buckets[key(expected[i])].push_back(i);
    std::vector<char> matched(expected.size(), 0);
    double worst_m = 0.0;
    for (const Eigen::Vector3f& e : out.free_rays_W) {
      const Eigen::Vector3d x = e.cast<double>();
      double best = 1e9;
      std::size_t best_i = 0;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = buckets.find(key(x + cell * Eigen::Vector3d(dx, dy, dz)));
            if (it == buckets.end()) continue;
            for (std::size_t i : it->second) {
              if ((expected[i] - x).norm() < best) best = (expected[i] - x).norm(), best_i = i;
            }
          }
        }
      }
      ASSERT_LT(best, 1e-3) << "a free ray ends nowhere near a camera ray: " << x.transpose();
      EXPECT_FALSE(matched[best_i]) << "two rays for pixel " << best_i;
      matched[best_i] = 1;
      worst_m = std::max(worst_m, best);
    }
    // float rays 5 m long: a few micrometres; a half-pixel offset would be 5 m / (2 fx) = 3 cm.
    EXPECT_LT(worst_m, 2e-5) << (world_frame ? "world" : "camera") << " frame";

    // The same pixels as another image size: not the camera's rays, not used.
    filter.filter(f.xyz.data(), 160 * 120, 120, 160, world_frame, T_WC, &out);
    EXPECT_TRUE(out.camera_model_mismatch);
    EXPECT_EQ(out.no_return_unused, 160u * 120u);
    EXPECT_TRUE(out.free_rays_W.empty());
  }
}

// A cloud whose width x height is not the camera's: reported, its +Inf pixels not used, its
// points still inserted. The same frame as 160 x 120 clears the open view.
TEST(Mapper, CloudOfAnotherImageSizeKeepsItsPointsButNotItsNoReturnRays) {
  const World world = world_of({Obstacle::cylinder({3.0, 0.4}, 0.3, 2.0)});
  MappingParams p = every_no_return_pixel();
  p.no_return_range_m = 8.0;  // the camera's max depth: the sky point below is 4.4 m away
  Rig good(p), other(p);
  ASSERT_TRUE(good.see(world, kStart, 0.0).inserted());
  const std::size_t inf_pixels = static_cast<std::size_t>(good.frame.no_return_points);
  ASSERT_GT(inf_pixels, 5000u);  // the upper half of the view, around the pillar
  other.t_ns += kFrameNs;
  other.mapper.add_pose({other.t_ns - 5'000'000, kStart, Eigen::Quaterniond::Identity()});
  other.mapper.add_pose({other.t_ns + 5'000'000, kStart, Eigen::Quaterniond::Identity()});
  const CloudReport r =
      other.mapper.insert_cloud(other.t_ns, "world", good.frame.xyz.data(), good.frame.xyz.size(), 320, 60);
  ASSERT_TRUE(r.inserted()) << r.message;
  EXPECT_TRUE(r.camera_model_mismatch);
  EXPECT_EQ(r.points_no_return, 0u);
  EXPECT_EQ(r.points_no_return_unused, inf_pixels);
  EXPECT_NE(r.message.find(std::to_string(inf_pixels) +
                           " no-return (+Inf) pixels not used: the cloud is 320 x 60, the camera "
                           "(camera_width_px x camera_height_px) 160 x 120"),
            std::string::npos)
      << r.message;
  const Eigen::Vector3d sky(4.0, -1.0, 1.5);  // above the horizon, beside the pillar
  EXPECT_EQ(good.mapper.map().state(sky), CellState::kFree);
  EXPECT_EQ(other.mapper.map().state(sky), CellState::kUnknown);
  const Eigen::Vector3d face(3.0 - 0.3 + 0.04, 0.4, 0.8);
  EXPECT_EQ(other.mapper.map().state(face), CellState::kOccupied);  // the points are in
}

// no_return_pixel_stride 4: each cloud uses one pixel in 16 (a 40 x 30 sub-grid of the 160 x 120
// image), the sub-grid moving each cloud, so that 16 clouds of open sky use every pixel exactly once:
// the same ray ends as one cloud with stride 1 (whose rays the test above checks against the camera).
TEST(CloudFilter, NoReturnStrideUsesEveryPixelOnceInStrideSquaredClouds) {
  sim::DepthCameraParams cam;
  cam.see_ground = false;
  sim::DepthCamera camera(cam, 1);
  MappingParams strided;
  strided.downsample_leaf_m = 0.01;  // no two ray ends merge
  ASSERT_EQ(strided.no_return_pixel_stride, 4);
  MappingParams every = every_no_return_pixel();
  every.downsample_leaf_m = 0.01;
  CloudFilter filter(strided), reference(every);
  const Eigen::Vector3d p_WB(0.0, 0.0, 5.0);
  const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.linear() = q_WB.toRotationMatrix() * sim::optical_rotation_BC(strided.camera_tilt_down_rad);
  T_WC.translation() = p_WB + q_WB * cam.position_B_m;
  sim::DepthFrame f;
  camera.render(World(), p_WB, q_WB, 0, &f);
  ASSERT_EQ(f.no_return_points, 160 * 120);
  FilteredCloud out;
  reference.filter(f.xyz.data(), 160 * 120, 160, 120, true, T_WC, &out);
  ASSERT_EQ(out.free_rays_W.size(), 160u * 120u);
  const auto less = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::vector<Eigen::Vector3f> all = out.free_rays_W, used;
  for (int cloud = 0; cloud < 16; ++cloud) {
    filter.filter(f.xyz.data(), 160 * 120, 160, 120, true, T_WC, &out);
    EXPECT_EQ(out.no_return, 1200u) << "cloud " << cloud;
    EXPECT_EQ(out.no_return_skipped, 160u * 120u - 1200u);
    ASSERT_EQ(out.free_rays_W.size(), 1200u);
    used.insert(used.end(), out.free_rays_W.begin(), out.free_rays_W.end());
  }
  std::sort(all.begin(), all.end(), less);
  std::sort(used.begin(), used.end(), less);
  ASSERT_EQ(used.size(), all.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < all.size(); ++i) worst = std::max(worst, double((all[i] - used[i]).norm()));
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace tabv::mapping
