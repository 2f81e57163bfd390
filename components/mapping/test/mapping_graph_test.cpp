// The mapping component in a graph with the simulator and the control loop
// (config/graphs/mapping.yaml): after a scripted 1.5 m flight through the pillars world, the
// latched /occupancy map holds the obstacles the camera saw, at the positions the world file
// gives, nothing where the world is empty, and no floor.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"
#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

dds_entity_t make_reader(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* topic, bool latched) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  if (latched) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  const dds_entity_t rd = dds_create_reader(pp, dds_create_topic(pp, desc, topic, nullptr, nullptr), q, nullptr);
  dds_delete_qos(q);
  return rd;
}

double status_value(const tabv_msgs_Status& s, const std::string& name) {
  for (uint32_t i = 0; i < s.values._length; ++i) {
    if (name == s.values._buffer[i].name) return s.values._buffer[i].value;
  }
  return -1.0;
}

TEST(MappingGraph, ScriptedFlightMapsThePillarsTheCameraSawAtTheirWorldPositions) {
  isolate_dds();
  const std::string source = TABV_SOURCE_DIR;
  GraphSpec spec = load_graph_file(source + "/config/graphs/mapping.yaml");
  RunOptions opts;
  opts.seed = 1;
  opts.library_dirs = {std::string(TABV_BINARY_DIR) + "/lib"};
  const dds_domainid_t domain = dds::resolve_domain_id(std::nullopt, spec.domain_id);
  dds_entity_t pp = dds::create_participant(domain, "/test_mapping_graph", dds::kUserDataTool);
  const dds_entity_t map_rd = make_reader(pp, &tabv_msgs_OccupancyMap_desc, "rt/occupancy", true);
  const dds_entity_t odom_rd = make_reader(pp, &tabv_msgs_Odometry_desc, "rt/odom", false);
  const dds_entity_t status_rd = make_reader(pp, &tabv_msgs_Status_desc, "rt/mapping/status", false);

  constexpr double kUntil_s = 6.0;  // the flight ends at 4 s; two more map publications
  std::vector<std::uint8_t> binary;
  double resolution_m = 0.0;
  int64_t map_stamp_ns = 0;
  double last_x = 0.0;
  double clouds_inserted = 0.0, clouds_dropped = -1.0;
  {
    Graph g(std::move(spec), opts);
    g.start();
    const auto deadline = std::chrono::steady_clock::now() + 150s;
    int64_t sim_ns = 0;
    while (sim_ns < static_cast<int64_t>(kUntil_s * 1e9) && std::chrono::steady_clock::now() < deadline) {
      void* samples[64] = {nullptr};
      dds_sample_info_t infos[64];
      int n = dds_take(odom_rd, samples, infos, 64, 64);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* m = static_cast<const tabv_msgs_Odometry*>(samples[i]);
        sim_ns = std::max(sim_ns, m->header.stamp_ns);
        last_x = m->p_W.x;
      }
      if (n > 0) dds_return_loan(odom_rd, samples, n);
      n = dds_take(status_rd, samples, infos, 64, 64);
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* s = static_cast<const tabv_msgs_Status*>(samples[i]);
        clouds_inserted = std::max(clouds_inserted, status_value(*s, "clouds_inserted"));
        clouds_dropped = std::max(clouds_dropped, status_value(*s, "clouds_dropped"));
      }
      if (n > 0) dds_return_loan(status_rd, samples, n);
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_GE(sim_ns, static_cast<int64_t>(kUntil_s * 1e9)) << "the graph did not reach t = " << kUntil_s << " s";
    std::this_thread::sleep_for(300ms);  // let the last map publication arrive
    void* samples[1] = {nullptr};
    dds_sample_info_t infos[1];
    const int n = dds_take(map_rd, samples, infos, 1, 1);
    if (n > 0 && infos[0].valid_data) {
      const auto* m = static_cast<const tabv_msgs_OccupancyMap*>(samples[0]);
      binary.assign(m->octomap_binary._buffer, m->octomap_binary._buffer + m->octomap_binary._length);
      resolution_m = m->resolution_m;
      map_stamp_ns = m->header.stamp_ns;
      EXPECT_STREQ(m->header.frame_id, "world");
    }
    if (n > 0) dds_return_loan(map_rd, samples, n);
    g.stop();
  }
  dds_delete(pp);

  EXPECT_NEAR(last_x, 1.5, 0.1) << "the scripted flight did not happen";
  ASSERT_FALSE(binary.empty()) << "no map on /occupancy";
  EXPECT_GT(map_stamp_ns, static_cast<int64_t>(4.0e9));
  EXPECT_GT(clouds_inserted, 30.0);  // 15 Hz for > 4 s
  // The simulator's first depth frame (t = 1 ms) comes before its first odometry (t = 5 ms): that
  // one is dropped ("no pose received yet"); none later.
  EXPECT_GE(clouds_dropped, 0.0);
  EXPECT_LE(clouds_dropped, 1.0);
  mapping::OccupancyMapOptions options;
  options.resolution_m = resolution_m;
  const mapping::OccupancyMap map = mapping::OccupancyMap::from_binary(binary.data(), binary.size(), options);

  // Every occupied voxel against the world file's obstacles.
  const sim::World world = sim::load_world(source + "/config/worlds/pillars.yaml");
  const auto& obstacles = world.obstacles();
  std::vector<int> near_count(obstacles.size(), 0);
  std::vector<double> sum_abs_distance(obstacles.size(), 0.0);
  int stray = 0, floor = 0;
  const std::vector<Eigen::Vector3d> occupied = map.occupied_voxels();
  for (const Eigen::Vector3d& c : occupied) {
    if (c.z() < 0.1) ++floor;
    int best = -1;
    double best_d = 1e9;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const double d = sim::obstacle_signed_distance(obstacles[i], c);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best_d > 0.5 * std::sqrt(3.0) * resolution_m + 0.01) {
      ++stray;
      continue;
    }
    ++near_count[static_cast<std::size_t>(best)];
    sum_abs_distance[static_cast<std::size_t>(best)] += std::abs(best_d);
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    std::printf("obstacle %zu (%s at %.1f, %.1f): %d voxels, mean |distance to its surface| %.3f m\n", i,
                sim::to_string(obstacles[i].shape), obstacles[i].center_xy_m.x(), obstacles[i].center_xy_m.y(),
                near_count[i], near_count[i] > 0 ? sum_abs_distance[i] / near_count[i] : 0.0);
  }
  std::printf("%zu occupied voxels, %d stray, %d below 0.1 m\n", occupied.size(), stray, floor);
  EXPECT_GT(occupied.size(), 300u);
  EXPECT_EQ(floor, 0);
  EXPECT_LE(stray, static_cast<int>(occupied.size()) / 100);  // nothing where the world is empty
  // In view from x = 0..1.5 m at 1 m height, looking along +x, within 8 m: the tall box at (3, 1),
  // the low yawed box at (5, -1.5), the wall at x = 8 and the tall cylinder at (4, -0.5). The low
  // cylinder at (10, 1) is behind the wall and beyond the range.
  ASSERT_EQ(obstacles.size(), 5u);
  for (int seen : {0, 1, 2, 3}) {
    EXPECT_GT(near_count[static_cast<std::size_t>(seen)], 20) << "obstacle " << seen << " missing from the map";
    if (near_count[static_cast<std::size_t>(seen)] > 0) {
      EXPECT_LT(sum_abs_distance[static_cast<std::size_t>(seen)] / near_count[static_cast<std::size_t>(seen)], 0.08);
    }
  }
  EXPECT_EQ(near_count[4], 0);
}

}  // namespace
}  // namespace tabv::test
