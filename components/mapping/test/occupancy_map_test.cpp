// OccupancyMap::insert against OctoMap itself, on the simulator's depth clouds of a drive and a
// climb past pillars (the same space seen again and again: voxels reach the clamping bounds, and
// subtrees are pruned and expanded again):
//  * hits only: octomap::OcTree::insertPointCloud, OctoMap's own scan insertion;
//  * hits and no-return rays: a plain reference on OctoMap's public primitives (a KeySet of the
//    ray keys, hits winning, then updateNode on every key, none skipped).
// The trees must be the same leaf for leaf, to the bit of each log-odds value. And
// PackedOccupancyMap, which rasterises the binary stream without building the octree, against
// from_binary + rasterise on those maps, on hand-made streams and on broken ones.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tabv/mapping/cloud_filter.hpp"
#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/sim/pinhole.hpp"
#include "tabv/sim/sensors.hpp"
#include "tabv/sim/world.hpp"

namespace tabv::mapping {
namespace {

using sim::Obstacle;
using sim::World;

octomap::point3d om(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }
octomap::point3d om(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

octomap::OcTree reference_tree(const OccupancyMapOptions& o) {
  octomap::OcTree tree(o.resolution_m);
  tree.setProbHit(o.prob_hit);
  tree.setProbMiss(o.prob_miss);
  tree.setClampingThresMin(o.clamping_min);
  tree.setClampingThresMax(o.clamping_max);
  tree.setOccupancyThres(o.occupancy_threshold);
  return tree;
}

// The scan's update as the OccupancyMap documents it, with nothing but OctoMap's primitives.
void reference_insert(octomap::OcTree* tree, const FilteredCloud& c) {
  const octomap::point3d origin = om(c.origin_W);
  octomap::KeySet hits, passed;
  octomap::KeyRay ray;
  for (const Eigen::Vector3f& p : c.hits_W) {
    octomap::OcTreeKey key;
    if (tree->coordToKeyChecked(om(p), key)) hits.insert(key);
  }
  for (const auto* rays : {&c.hits_W, &c.free_rays_W}) {
    for (const Eigen::Vector3f& p : *rays) {
      if (tree->computeRayKeys(origin, om(p), ray)) passed.insert(ray.begin(), ray.end());
    }
  }
  for (const octomap::OcTreeKey& k : passed) {
    if (hits.count(k) == 0) tree->updateNode(k, false, false);
  }
  for (const octomap::OcTreeKey& k : hits) tree->updateNode(k, true, false);
}

// Same leaves (keys, sizes) with bit-identical log-odds, and the same number of nodes.
void expect_same_tree(const octomap::OcTree& a, const octomap::OcTree& b, int scan) {
  ASSERT_EQ(a.size(), b.size()) << "scan " << scan;
  auto ia = a.begin_leafs();
  auto ib = b.begin_leafs();
  std::size_t leaves = 0;
  for (; ia != a.end_leafs() && ib != b.end_leafs(); ++ia, ++ib, ++leaves) {
    ASSERT_TRUE(ia.getKey() == ib.getKey()) << "scan " << scan << ", leaf " << leaves;
    ASSERT_EQ(ia.getDepth(), ib.getDepth()) << "scan " << scan << ", leaf " << leaves;
    ASSERT_EQ(ia->getLogOdds(), ib->getLogOdds()) << "scan " << scan << ", leaf " << leaves;
  }
  EXPECT_TRUE(ia == a.end_leafs() && ib == b.end_leafs()) << "scan " << scan << ": leaf counts differ";
}

// The clouds of a camera driving past and then climbing over a few pillars and a wall, filtered
// as the Mapper does (every no-return pixel, so that there are many free rays).
std::vector<FilteredCloud> drive_and_climb() {
  const World world(sim::WorldInfo{},
                    {Obstacle::box({4.0, 1.0}, {0.8, 0.8}, 1.2, 0.3), Obstacle::cylinder({6.0, -1.2}, 0.4, 2.0),
                     Obstacle::box({9.0, 0.0}, {0.3, 6.0}, 1.0)});
  sim::DepthCameraParams cam;
  cam.depth_noise_coeff_per_m = 0.002;
  sim::DepthCamera camera(cam, 11);
  MappingParams params;
  params.no_return_pixel_stride = 1;
  CloudFilter filter(params);
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
  T_BC.linear() = sim::optical_rotation_BC(params.camera_tilt_down_rad);
  T_BC.translation() =
      Eigen::Vector3d(params.camera_position_B_m[0], params.camera_position_B_m[1], params.camera_position_B_m[2]);
  std::vector<FilteredCloud> clouds;
  sim::DepthFrame frame;
  for (int i = 0; i < 60; ++i) {
    const double s = i / 10.0;  // 6 m along x, rising to 1.8 m and yawing back and forth
    const Eigen::Vector3d p_WB(1.5 * s, 0.3 * std::sin(s), 0.15 + 0.3 * std::max(0.0, s - 3.0) * 2.0);
    const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(0.4 * std::sin(1.3 * s), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.1 * std::sin(2.0 * s), Eigen::Vector3d::UnitY()));
    camera.render(world, p_WB, q_WB, 1'000'000'000 + i * 66'666'667LL, &frame);
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
    T_WB.linear() = q_WB.toRotationMatrix();
    T_WB.translation() = p_WB;
    FilteredCloud c;
    filter.filter(frame.xyz.data(), frame.xyz.size() / 3, static_cast<std::uint32_t>(frame.width),
                  static_cast<std::uint32_t>(frame.height), frame.world_frame, T_WB * T_BC, &c);
    clouds.push_back(std::move(c));
  }
  return clouds;
}

TEST(OccupancyMap, InsertEqualsOctomapsInsertPointCloud) {
  const std::vector<FilteredCloud> clouds = drive_and_climb();
  OccupancyMap map;
  octomap::OcTree ref = reference_tree(map.options());
  std::size_t hits = 0;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const FilteredCloud& c = clouds[i];
    map.insert(c.origin_W, c.hits_W, {});
    octomap::Pointcloud scan;
    for (const Eigen::Vector3f& p : c.hits_W) scan.push_back(om(p));
    ref.insertPointCloud(scan, om(c.origin_W), -1.0, false, false);
    hits += c.hits_W.size();
    expect_same_tree(map.octree(), ref, static_cast<int>(i));
  }
  EXPECT_GT(hits, 20000u);
  EXPECT_GT(map.octree().getNumLeafNodes(), 10000u);
}

TEST(OccupancyMap, InsertWithNoReturnRaysEqualsThePlainReference) {
  const std::vector<FilteredCloud> clouds = drive_and_climb();
  OccupancyMap map;
  octomap::OcTree ref = reference_tree(map.options());
  std::size_t free_rays = 0;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const FilteredCloud& c = clouds[i];
    map.insert(c.origin_W, c.hits_W, c.free_rays_W);
    reference_insert(&ref, c);
    free_rays += c.free_rays_W.size();
    expect_same_tree(map.octree(), ref, static_cast<int>(i));
  }
  EXPECT_GT(free_rays, 100000u);
  // The scans cover the same space many times: many voxels are at a clamping bound.
  std::size_t clamped = 0;
  for (auto it = ref.begin_leafs(); it != ref.end_leafs(); ++it) {
    clamped += it->getLogOdds() <= ref.getClampingThresMinLog() || it->getLogOdds() >= ref.getClampingThresMaxLog();
  }
  EXPECT_GT(clamped, 1000u);
}

// known_volume_m3 is the sum over OctoMap's leaf iterator to the bit, and to_binary is
// OctoMap's writeBinaryData byte for byte, on the map as it grows.
TEST(OccupancyMap, KnownVolumeAndBinaryStreamAreOctomaps) {
  const std::vector<FilteredCloud> clouds = drive_and_climb();
  OccupancyMap map;
  EXPECT_EQ(map.known_volume_m3(), 0.0);
  EXPECT_TRUE(map.to_binary().empty());
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    map.insert(clouds[i].origin_W, clouds[i].hits_W, clouds[i].free_rays_W);
    if (i % 10 != 0 && i + 1 != clouds.size()) continue;
    double v = 0.0;
    for (auto it = map.octree().begin_leafs(); it != map.octree().end_leafs(); ++it) {
      const double size = it.getSize();
      v += size * size * size;
    }
    EXPECT_EQ(map.known_volume_m3(), v) << "cloud " << i;
    EXPECT_GT(v, 10.0);
    std::stringstream ss(std::ios::out | std::ios::in | std::ios::binary);
    map.octree().writeBinaryData(ss);
    const std::string expected = ss.str();
    const std::vector<std::uint8_t> bytes = map.to_binary();
    ASSERT_EQ(bytes.size(), expected.size()) << "cloud " << i;
    EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), expected.begin(),
                           [](std::uint8_t a, char b) { return a == static_cast<std::uint8_t>(b); }))
        << "cloud " << i;
  }
}

// The grid of from_binary(bytes).rasterise() and of PackedOccupancyMap(bytes).rasterise(), or the
// same error from both.
// Returns the number of voxels known (free or occupied) and occupied.
std::pair<std::size_t, std::size_t> expect_same_raster(const std::vector<std::uint8_t>& bytes,
                                                       const OccupancyGrid& geometry, const std::string& what) {
  OccupancyMapOptions options;
  OccupancyGrid a = geometry, b = geometry;
  std::string error_a, error_b;
  try {
    OccupancyMap::from_binary(bytes.data(), bytes.size(), options).rasterise(&a);
  } catch (const std::exception& e) {
    error_a = e.what();
  }
  try {
    PackedOccupancyMap(bytes.data(), bytes.size(), options).rasterise(&b);
  } catch (const std::exception& e) {
    error_b = e.what();
  }
  EXPECT_EQ(error_a, error_b) << what;
  if (!error_a.empty() || !error_b.empty()) return {0, 0};
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.cells().size(); ++i) differ += a.cells()[i] != b.cells()[i];
  EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << a.cells().size() << " voxels differ";
  return {a.cells().size() - a.count(CellState::kUnknown), a.count(CellState::kOccupied)};
}

std::vector<OccupancyGrid> windows() {
  std::vector<OccupancyGrid> out;
  out.push_back(OccupancyGrid::aligned({-1.0, -3.0, 0.0}, {9.0, 3.0, 2.5}, 0.1));       // the drive's window
  out.push_back(OccupancyGrid::aligned({3.3, 0.2, 0.05}, {4.9, 1.9, 1.4}, 0.1));        // around the first pillar
  out.push_back(OccupancyGrid::aligned({-20.0, -20.0, -1.0}, {20.0, 20.0, 4.0}, 0.2));  // larger than the map
  out.push_back(OccupancyGrid({2.03, -1.51, 0.07}, {40, 33, 17}, 0.1));                 // off the lattice
  out.push_back(OccupancyGrid({1.0, -2.0, 0.0}, {12, 9, 5}, 0.35));                     // coarser than the map
  out.push_back(OccupancyGrid({30.0, 30.0, 0.0}, {10, 10, 10}, 0.1));                   // away from the map
  out.push_back(OccupancyGrid({4000.0, 0.0, 0.0}, {10, 10, 10}, 0.1));                  // beyond the octree's keys
  return out;
}

TEST(PackedOccupancyMap, RasterisesAsTheOctreeReadFromTheStream) {
  const std::vector<FilteredCloud> clouds = drive_and_climb();
  OccupancyMap map;
  std::size_t occupied = 0;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    map.insert(clouds[i].origin_W, clouds[i].hits_W, clouds[i].free_rays_W);
    if (i % 15 != 0 && i + 1 != clouds.size()) continue;
    const std::vector<std::uint8_t> bytes = map.to_binary();
    for (const OccupancyGrid& w : windows()) {
      occupied += expect_same_raster(bytes, w, "map after cloud " + std::to_string(i)).second;
    }
  }
  EXPECT_GT(occupied, 10000u);
  EXPECT_GT(map.to_binary().size(), 20000u);
}

TEST(PackedOccupancyMap, HandMadeAndBrokenStreams) {
  // Two bits per child: 1 free leaf, 2 occupied leaf, 3 children follow.
  const auto node = [](std::initializer_list<std::pair<unsigned, unsigned>> children) {
    std::uint16_t bits = 0;
    for (const auto& [i, code] : children) bits = static_cast<std::uint16_t>(bits | code << (2 * i));
    return std::vector<std::uint8_t>{static_cast<std::uint8_t>(bits & 0xff), static_cast<std::uint8_t>(bits >> 8)};
  };
  const auto cat = [](std::vector<std::vector<std::uint8_t>> parts) {
    std::vector<std::uint8_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
  };
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> streams;
  streams.push_back({"empty", {}});
  streams.push_back({"a root without children", node({})});
  streams.push_back({"big leaves at the root", node({{0, 2}, {3, 1}, {6, 2}})});
  // A chain of nodes down past the tree's 16 levels (read by OctoMap, used to the 16th) into the
  // cube at the origin (child 7 of the root, then child 0 each level), with leaves on the way;
  // and a node "with children" that has none.
  std::vector<std::vector<std::uint8_t>> chain;
  for (int d = 0; d < 20; ++d) {
    chain.push_back(node({{d == 0 ? 7u : 0u, 3}, {1u + static_cast<unsigned>(d % 6), d % 3 == 0 ? 2u : 1u}}));
  }
  chain.push_back(node({{1, 1}, {5, 2}}));
  streams.push_back({"deeper than the tree", cat(chain)});
  std::vector<std::vector<std::uint8_t>> free_chain;
  for (int d = 0; d < 18; ++d) free_chain.push_back(node({{d == 0 ? 7u : 0u, 3}}));
  free_chain.push_back(node({{2, 1}}));
  streams.push_back({"free below the 16th level", cat(free_chain)});
  streams.push_back({"children promised, none given", cat({node({{0, 3}, {1, 2}}), node({})})});
  const std::vector<std::uint8_t> good = cat(chain);
  streams.push_back({"one byte", {0x03}});
  streams.push_back({"ended early", std::vector<std::uint8_t>(good.begin(), good.end() - 3)});
  streams.push_back({"ended early by one node", std::vector<std::uint8_t>(good.begin(), good.end() - 2)});
  streams.push_back({"trailing bytes", cat({good, node({{0, 2}})})});
  // At 0.1 m the 16-level tree spans +-3276.8 m: the windows near the origin see its smallest cubes.
  std::vector<OccupancyGrid> grids = windows();
  grids.push_back(OccupancyGrid({-0.05, -0.05, -0.05}, {12, 12, 12}, 0.02));
  grids.push_back(OccupancyGrid({-0.3, -0.3, -0.3}, {60, 60, 60}, 0.02));
  grids.push_back(OccupancyGrid({-3270.0, -3270.0, -3270.0}, {66, 66, 66}, 99.0));
  std::size_t known = 0, occupied = 0;
  for (const auto& [what, bytes] : streams) {
    for (const OccupancyGrid& g : grids) {
      const auto [k, o] = expect_same_raster(bytes, g, what);
      known += k;
      occupied += o;
    }
  }
  EXPECT_GT(known, occupied);
  EXPECT_GT(occupied, 1000u);
  EXPECT_THROW(PackedOccupancyMap(nullptr, 4, OccupancyMapOptions{}), std::runtime_error);
}

}  // namespace
}  // namespace tabv::mapping
