// The pipeline with the simulator's own depth camera (tabv::sim::DepthCamera ray-casting a
// World): pillars land where the world file puts them, stay when out of view, cells seen free
// again are cleared, the floor never becomes an obstacle, and bad clouds never reach the map.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/mapper.hpp"
#include "tabv/sim/sensors.hpp"
#include "tabv/sim/world.hpp"

namespace tabv::mapping {
namespace {

using sim::Obstacle;
using sim::World;

constexpr std::int64_t kFrameNs = 66'666'667;  // 15 Hz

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
  // Tall enough that every ray through the pillar ends on it: a ray without a return (NaN)
  // carries no information and clears nothing.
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
  EXPECT_NE(r.message.find("100 no return"), std::string::npos) << r.message;

  std::vector<float> infs = {inf, 0, 1, 2, -inf, 1, 0, 0, inf};
  r = m.insert_cloud(t, "world", infs.data(), infs.size(), 3, 1);
  EXPECT_EQ(r.status, CloudStatus::kNoValidPoints);
  EXPECT_NE(r.message.find("3 Inf/partial NaN"), std::string::npos) << r.message;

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
  EXPECT_EQ(m.clouds_dropped(), 9u);
  EXPECT_EQ(m.map().leaf_count(), leaves);
  EXPECT_EQ(m.map().to_binary(), bytes);  // the map is untouched

  // A real frame with some points broken: those are filtered and counted, the rest inserted.
  rig.camera.render(world, kStart, Eigen::Quaterniond::Identity(), t, &rig.frame);
  for (int i = 0; i < 500; ++i) rig.frame.xyz[static_cast<std::size_t>(3 * (i * 37) + i % 3)] = i % 2 ? inf : nan;
  r = m.insert_cloud(t, "world", rig.frame.xyz.data(), rig.frame.xyz.size(), 160, 120);
  EXPECT_TRUE(r.inserted());
  EXPECT_GE(r.points_invalid, 250u);  // every Inf, and the NaNs put into pixels with a return
  EXPECT_NE(r.message.find("Inf or partial NaN filtered out"), std::string::npos) << r.message;
  EXPECT_EQ(placement(m.map(), world, 0.1, 0.1).far, 0u);
}

}  // namespace
}  // namespace tabv::mapping
