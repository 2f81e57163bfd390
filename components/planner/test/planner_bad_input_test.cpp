// Bad input on each input of the planner component (alone in a sim-time graph whose clock the test
// sets), written from a DDS participant of the test: every sample is rejected with a status that
// names the topic and the field, no trajectory follows a bad goal, map or state (the plan of the
// good goal stays in force: the next trajectory out is the one of the next good goal, id 2), a check
// with a good stamp is still acknowledged on planner_ack, and a good goal afterwards is planned.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "bad_input.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::test {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(PlannerBadInput, RejectsBadGoalsMapsAndOdometryAndPublishesNoTrajectoryForThem) {
  Probe probe("/test_planner_bad_input");
  const dds_entity_t goal_wr = probe.writer(&tabv_msgs_Goal_desc, "/goal", true);
  const dds_entity_t map_wr = probe.writer(&tabv_msgs_OccupancyMap_desc, "/occupancy", true);
  const dds_entity_t odom_wr = probe.writer(&tabv_msgs_Odometry_desc, "/odom");
  const dds_entity_t traj_rd = probe.reader(&tabv_msgs_Trajectory_desc, "/trajectory", true);
  const dds_entity_t ack_rd = probe.reader(&tabv_msgs_Clock_desc, "/planner_ack");
  const dds_entity_t status_rd = probe.reader(&tabv_msgs_Status_desc, "/planner/status");
  const std::unique_ptr<Graph> g = start_alone(R"(
clock: sim
components:
  - name: planner
    library: tabv_planner_component
    params: {max_map_mb: 0.1, replan: {geofence: {min_xy_m: [-50, -50], max_xy_m: [50, 50]}}}
)");
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  for (dds_entity_t w : {goal_wr, map_wr, odom_wr}) ASSERT_TRUE(wait_writer_matched(w));
  for (dds_entity_t r : {traj_rd, ack_rd, status_rd}) ASSERT_TRUE(wait_reader_matched(r));

  const double z = model::VehicleParams{}.contact_height_m();
  int64_t t_ns = 20'000 * kMs;
  auto goal_at = [&](uint64_t id, double x) {
    tabv_msgs_Goal m{};
    m.header.stamp_ns = t_ns - 50 * kMs;
    m.id = id;
    m.p_W = {x, 0.0, z};
    m.allow_terrestrial = true;
    m.tolerance_m = 0.3;
    return m;
  };
  auto at_rest = [&](int64_t stamp) {
    tabv_msgs_Odometry o{};
    o.header.stamp_ns = stamp;
    o.p_W = {0.0, 0.0, z};
    o.q_WB = {1.0, 0.0, 0.0, 0.0};
    o.mode = tabv_msgs_MODE_TERRESTRIAL;
    return o;
  };
  auto acked = [&](int64_t stamp) {
    return take_until<tabv_msgs_Clock>(ack_rd, [&](const tabv_msgs_Clock& c) { return c.now_ns == stamp; });
  };
  // A check at the next multiple of 0.1 s from a state at rest at the origin; true when acknowledged.
  auto check = [&] {
    t_ns += 100 * kMs;
    clock->set(t_ns);
    const tabv_msgs_Odometry o = at_rest(t_ns);
    EXPECT_GE(dds_write(odom_wr, &o), 0);
    return acked(t_ns);
  };
  auto next_trajectory = [&](uint64_t* id) {
    return take_until<tabv_msgs_Trajectory>(traj_rd, [&](const tabv_msgs_Trajectory& m) {
      *id = m.id;
      return true;
    });
  };
  const tabv_msgs_Goal first = goal_at(1, 3.0);
  ASSERT_GE(dds_write(goal_wr, &first), 0);
  ASSERT_TRUE(check());
  uint64_t traj_id = 0;
  ASSERT_TRUE(next_trajectory(&traj_id)) << "no plan for the good goal";
  EXPECT_EQ(traj_id, 1u);

  int inputs = 0;
  double rejected = 0;
  const std::vector<BadCase<tabv_msgs_Goal>> bad_goals = {
      {"NaN p_W.x", "p_W.x", [](tabv_msgs_Goal* m) { m->p_W.x = kNaN; }},
      {"Inf p_W.y", "p_W.y", [](tabv_msgs_Goal* m) { m->p_W.y = kInf; }},
      {"1e9 m away", "p_W.x", [](tabv_msgs_Goal* m) { m->p_W.x = 1e9; }},
      {"NaN heading", "yaw_rad",
       [](tabv_msgs_Goal* m) {
         m->has_heading = true;
         m->yaw_rad = kNaN;
       }},
      {"zero tolerance", "tolerance_m", [](tabv_msgs_Goal* m) { m->tolerance_m = 0.0; }},
      {"NaN tolerance", "tolerance_m", [](tabv_msgs_Goal* m) { m->tolerance_m = kNaN; }},
      {"no mode", "allow_terrestrial and allow_aerial", [](tabv_msgs_Goal* m) { m->allow_terrestrial = false; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](tabv_msgs_Goal* m) { m->header.stamp_ns += 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Goal* m) { m->header.stamp_ns = -1; }},
      {"outside the geofence", "replan.geofence", [](tabv_msgs_Goal* m) { m->p_W.y = 50.5; }},
  };
  uint64_t goal_id = 2;
  for (const auto& b : bad_goals) {
    tabv_msgs_Goal m = goal_at(goal_id++, 5.0);  // a new goal: it would be planned if taken
    b.spoil(&m);
    ASSERT_GE(dds_write(goal_wr, &m), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "goal rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.level, tabv_msgs_STATUS_WARN);
    EXPECT_EQ(s.value("rejected_goal"), ++rejected) << b.what;
    ASSERT_TRUE(check()) << b.what;
    ++inputs;
  }
  rejected = 0;
  std::vector<uint8_t> big(200'000, 0);
  const std::vector<BadCase<Message<tabv_msgs_OccupancyMap>>> bad_maps = {
      {"empty octomap_binary", "octomap_binary is empty", [](Message<tabv_msgs_OccupancyMap>*) {}},
      {"NaN resolution", "resolution_m", [](Message<tabv_msgs_OccupancyMap>* m) { (*m)->resolution_m = kNaN; }},
      {"zero resolution", "resolution_m", [](Message<tabv_msgs_OccupancyMap>* m) { (*m)->resolution_m = 0.0; }},
      {"200 kB > max_map_mb 0.1", "octomap_binary has 200000 bytes",
       [&](Message<tabv_msgs_OccupancyMap>* m) { borrow_sequence((*m)->octomap_binary, big.data(), big.size()); }},
      {"garbage octomap_binary", "octomap_binary: ",
       [&](Message<tabv_msgs_OccupancyMap>* m) { borrow_sequence((*m)->octomap_binary, big.data(), 1000); }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](Message<tabv_msgs_OccupancyMap>* m) {
         borrow_sequence((*m)->octomap_binary, big.data(), 1000);
         (*m)->header.stamp_ns = t_ns + 1'000'000 * kMs;
       }},
  };
  for (const auto& b : bad_maps) {
    Message<tabv_msgs_OccupancyMap> m;
    m->header.stamp_ns = t_ns;
    m->resolution_m = 0.1;
    b.spoil(&m);
    ASSERT_GE(dds_write(map_wr, &*m), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "occupancy rejected: ", &s)) << b.what;
    EXPECT_NE(s.message.find(b.field), std::string::npos) << b.what << ": " << s.message;
    EXPECT_EQ(s.value("rejected_occupancy"), ++rejected) << b.what;
    borrow_sequence(m->octomap_binary, static_cast<uint8_t*>(nullptr), 0);  // not the message's to free
    ASSERT_TRUE(check()) << b.what;
    ++inputs;
  }
  rejected = 0;
  const std::vector<BadCase<tabv_msgs_Odometry>> bad_odom = {
      {"NaN p_W.x", "p_W.x", [](tabv_msgs_Odometry* m) { m->p_W.x = kNaN; }},
      {"1e9 m position", "p_W.y", [](tabv_msgs_Odometry* m) { m->p_W.y = 1e9; }},
      {"NaN q_WB.x", "q_WB.x", [](tabv_msgs_Odometry* m) { m->q_WB.x = kNaN; }},
      {"Inf v_W.x", "v_W.x", [](tabv_msgs_Odometry* m) { m->v_W.x = kInf; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [](tabv_msgs_Odometry* m) { m->header.stamp_ns += 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = -100 * kMs; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = 100 * kMs; }},
  };
  for (const auto& b : bad_odom) {
    t_ns += 100 * kMs;
    clock->set(t_ns);
    tabv_msgs_Odometry o = at_rest(t_ns);
    b.spoil(&o);
    ASSERT_GE(dds_write(odom_wr, &o), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "odom rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.value("rejected_odom"), ++rejected) << b.what;
    if (b.field != "header.stamp_ns") {
      EXPECT_TRUE(acked(t_ns)) << b.what << ": the check was not acknowledged";
    }
    ASSERT_TRUE(check()) << b.what;
    ++inputs;
  }
  // A good new goal: planned, and its trajectory is the first since the good one (id 2).
  const tabv_msgs_Goal last = goal_at(100, 5.0);
  ASSERT_GE(dds_write(goal_wr, &last), 0);
  ASSERT_TRUE(check());
  ASSERT_TRUE(next_trajectory(&traj_id)) << "no plan for the good goal after the bad input";
  EXPECT_EQ(traj_id, 2u) << "trajectories were published for bad input";
  std::printf("planner: %d bad inputs tried (goal %zu, occupancy %zu, odom %zu)\n", inputs, bad_goals.size(),
              bad_maps.size(), bad_odom.size());
  g->stop();
}

}  // namespace
}  // namespace tabv::test
