// A short navigation through the whole graph (config/navigation.yaml on the fence20 world: 16 m,
// one full-width fence): every goal reached, no collision, no lockstep timeout, at least one flight
// segment (the fence cannot be driven around), and the run report renders.
#include <gtest/gtest.h>

#include <fstream>

#include "process.hpp"
#include "tabv/bench/navigation.hpp"

namespace tabv::test {
namespace {

TEST(Navigation, ShortRunOverAFenceReachesTheGoalWithoutCollision) {
  isolate_dds();
  bench::NavigationOptions o;
  o.world_file = std::string(TABV_SOURCE_DIR) + "/config/worlds/fence20.yaml";
  o.goals_file = std::string(TABV_SOURCE_DIR) + "/config/goals/fence20.yaml";
  o.seed = 1;
  o.max_sim_time_s = 70.0;
  o.max_wall_time_s = 400.0;
  const bench::NavigationResult r = bench::run_navigation(o);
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
  // The report holds the path and the obstacles (rendering is checked in a browser by test_report).
  const std::string html = bench::html_report(r);
  EXPECT_NE(html.find("class=\"path\""), std::string::npos);
  EXPECT_NE(html.find("class=\"obstacle\""), std::string::npos);
  std::ofstream(std::string(TABV_BINARY_DIR) + "/navigation_report_test.html") << html;
  std::ofstream csv(std::string(TABV_BINARY_DIR) + "/navigation_path_test.csv");
  csv.precision(17);
  for (const bench::PathSample& p : r.path)
    csv << p.t_s << "," << p.p_W.x() << "," << p.p_W.y() << "," << p.p_W.z() << "\n";
  std::printf("navigation: %s\n", bench::to_json(r).dump().c_str());
}

}  // namespace
}  // namespace tabv::test
