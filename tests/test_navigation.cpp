// A short navigation through the whole graph (config/navigation.yaml on the fence20 world: 16 m,
// one full-width fence): every goal reached, no collision, no lockstep timeout, at least one flight
// segment (the fence cannot be driven around), and the run report renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <utility>
#include <vector>

#include "process.hpp"
#include "tabv/bench/navigation.hpp"

namespace tabv::test {
namespace {

// config/navigation.yaml on the fence20 world and goals.
bench::NavigationOptions Fence20(std::uint64_t seed, double max_sim_time_s, double max_wall_time_s) {
  bench::NavigationOptions o;
  o.world_file = std::string(TABV_SOURCE_DIR) + "/config/worlds/fence20.yaml";
  o.goals_file = std::string(TABV_SOURCE_DIR) + "/config/goals/fence20.yaml";
  o.seed = seed;
  o.max_sim_time_s = max_sim_time_s;
  o.max_wall_time_s = max_wall_time_s;
  return o;
}

TEST(Navigation, ShortRunOverAFenceReachesTheGoalWithoutCollision) {
  isolate_dds();
  const bench::NavigationResult r = bench::run_navigation(Fence20(1, 70.0, 400.0));
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.goals_total, 1);
  EXPECT_EQ(r.goals_reached, 1);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.lockstep_timeouts, 0);
  EXPECT_GE(r.mode_switches, 2) << "takeoff and landing";
  EXPECT_GT(r.flight_distance_m, 0.5);
  // The straight line is 16 m; a detour of more than twice that is a planning fault.
  EXPECT_GT(r.distance_m, 15.0);
  EXPECT_LT(r.distance_m, 32.0);
  EXPECT_GT(r.replans, 0);
  EXPECT_GT(r.energy_J, 0.0);
  // Over the fence, not round it outside the world (the planner's geofence; measured 0).
  EXPECT_LT(r.max_outside_bounds_m, 0.1);
  // The report holds the path and the obstacles (rendering is checked in a browser by test_report).
  const std::string html = bench::html_report(r);
  EXPECT_NE(html.find("class=\"path\""), std::string::npos);
  EXPECT_NE(html.find("class=\"obstacle\""), std::string::npos);
  std::ofstream(std::string(TABV_BINARY_DIR) + "/navigation_report_test.html") << html;
  std::ofstream csv(std::string(TABV_BINARY_DIR) + "/navigation_path_test.csv");
  csv.precision(17);
  for (const bench::PathSample& p : r.path)
    csv << p.t_s << "," << p.p_W.x() << "," << p.p_W.y() << "," << p.p_W.z() << "," << p.aerial << ","
        << p.tracking_error_m << "," << p.speed_mps << "," << p.tilt_rad << "\n";
  std::printf("navigation: %s\n", bench::to_json(r).dump().c_str());
}

// The planner's geofence comes from the simulator's world file, unless the graph gives one.
TEST(Navigation, PlannerIsFencedToTheWorldsBoundsUnlessTheGraphSaysOtherwise) {
  const std::string graph = std::string(TABV_SOURCE_DIR) + "/config/navigation.yaml";
  GraphSpec spec = load_graph_file(graph);
  ASSERT_TRUE(bench::fence_planner_to_world(&spec, graph));
  const ComponentSpec* planner = nullptr;
  for (const ComponentSpec& c : spec.components) {
    if (c.library == "tabv_planner_component") planner = &c;
  }
  ASSERT_NE(planner, nullptr);
  const YAML::Node fence = planner->params["replan"]["geofence"];
  // config/worlds/forest20.yaml: bounds_m {min_xy: [-10, -10], max_xy: [10, 10]}
  EXPECT_EQ(fence["min_xy_m"].as<std::vector<double>>(), (std::vector<double>{-10.0, -10.0}));
  EXPECT_EQ(fence["max_xy_m"].as<std::vector<double>>(), (std::vector<double>{10.0, 10.0}));
  // Given by the graph: kept.
  EXPECT_FALSE(bench::fence_planner_to_world(&spec, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)));
  EXPECT_EQ(fence["min_xy_m"].as<std::vector<double>>(), (std::vector<double>{-10.0, -10.0}));
}

// Same seed, same run: the lockstep makes the whole graph (camera, mapping, planner, mission, NMPC,
// INDI) repeatable to the bit, whatever the machine's load. The first 12 s cover the first plans,
// replans on new maps and the drive towards the fence; a simulator that stepped once without the
// controllers' answer (as it did when an ack callback re-entered its loop) differs by 1e-7 m
// within 2 s and fails here.
TEST(Navigation, SameSeedSameRun) {
  isolate_dds();
  const bench::NavigationOptions o = Fence20(3, 12.0, 200.0);
  const bench::NavigationResult a = bench::run_navigation(o);
  const bench::NavigationResult b = bench::run_navigation(o);
  // The harness stops when it sees the sim time past 12 s, which the simulator may have passed by a
  // step or two more in one run (wall timing): the runs are compared up to 11.5 s.
  constexpr double kCompareUntilS = 11.5;
  const auto until = [](const bench::NavigationResult& r) {
    std::size_t n = 0;
    while (n < r.path.size() && r.path[n].t_s <= kCompareUntilS) ++n;
    return n;
  };
  const std::size_t n = until(a);
  ASSERT_GT(n, 200u);
  ASSERT_EQ(n, until(b));
  ASSERT_GT(a.path.back().t_s, kCompareUntilS);
  ASSERT_GT(b.path.back().t_s, kCompareUntilS);
  std::size_t first_difference = n;
  for (std::size_t i = 0; i < n && first_difference == n; ++i) {
    if (a.path[i].t_s != b.path[i].t_s || a.path[i].p_W != b.path[i].p_W) first_difference = i;
  }
  EXPECT_EQ(first_difference, n) << "runs differ from t = " << a.path[std::min(first_difference, n - 1)].t_s << " s";
  // The same plans, with the same start times, up to then.
  const auto plans_until = [](const bench::NavigationResult& r) {
    std::vector<std::pair<std::uint64_t, double>> plans;
    for (const bench::PlannedTrajectory& t : r.trajectories) {
      if (t.start_time_s <= kCompareUntilS) plans.emplace_back(t.id, t.start_time_s);
    }
    return plans;
  };
  EXPECT_GT(plans_until(a).size(), 2u);
  EXPECT_EQ(plans_until(a), plans_until(b));
  EXPECT_EQ(a.lockstep_timeouts, 0);
  EXPECT_EQ(b.lockstep_timeouts, 0);
}

// Issue 16, faults: with 20 % of the depth clouds, IMU samples and rotor-speed samples not published
// (seeded drops in the simulator), the short navigation still reaches its goal without a collision.
// The count checks that the drops happened (about 20 % of 1 kHz IMU and rotor speeds and 15 Hz clouds).
TEST(Navigation, ShortRunSurvivesDroppedSensorSamples) {
  isolate_dds();
  bench::NavigationOptions o = Fence20(1, 70.0, 400.0);
  for (const char* k : {"drop_cloud_fraction", "drop_imu_fraction", "drop_rotor_speed_fraction"}) o.sim_params[k] = 0.2;
  const bench::NavigationResult r = bench::run_navigation(o);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.lockstep_timeouts, 0);
  EXPECT_GE(r.mode_switches, 2) << "takeoff and landing";
  // 2 x 1 kHz + 15 Hz for the whole run, a fifth of it (the status comes at 1 Hz: the last second
  // may be missing from the count).
  EXPECT_GT(r.dropped_sensor_samples, 0.15 * 2015.0 * (r.sim_time_s - 1.0));
  EXPECT_LT(r.dropped_sensor_samples, 0.25 * 2015.0 * r.sim_time_s);
  // The clouds on their own (15 Hz): the IMU and rotor speeds would hide a cloud drop that fails.
  EXPECT_GT(r.dropped_clouds, 0.1 * 15.0 * (r.sim_time_s - 1.0));
  EXPECT_LT(r.dropped_clouds, 0.3 * 15.0 * r.sim_time_s);
  std::printf("navigation with drops: %s\n", bench::to_json(r).dump().c_str());
}

}  // namespace
}  // namespace tabv::test
