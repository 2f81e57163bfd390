// Bad odometry at the mission component's checks (alone in a sim-time graph whose clock the test
// sets), written from a DDS participant of the test: every sample is rejected with a status that
// names the field, the goal in force stays (a state from the future at the goal would have reached
// it), a check with a good stamp is still acknowledged on mission_ack, and a good state at the goal
// afterwards reaches it (the next goal goes out).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bad_input.hpp"
#include "tabv/runtime/graph.hpp"

namespace tabv::test {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(MissionBadInput, RejectsBadOdometryAndKeepsTheGoal) {
  Probe probe("/test_mission_bad_input");
  const std::string goals = "/tmp/tabv_mission_bad_input_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream f(goals);
    f << "on_unreachable: skip\ndefault_timeout_s: 30\ngoals:\n"
         "  - {position_m: [4.0, 0.0, 1.0], modes: aerial, tolerance_m: 0.5}\n"
         "  - {position_m: [8.0, 0.0, 1.0], modes: aerial, tolerance_m: 0.5}\n";
  }
  const dds_entity_t odom_wr = probe.writer(&tabv_msgs_Odometry_desc, "/odom");
  const dds_entity_t goal_rd = probe.reader(&tabv_msgs_Goal_desc, "/goal", true);
  const dds_entity_t ack_rd = probe.reader(&tabv_msgs_Clock_desc, "/mission_ack");
  const dds_entity_t status_rd = probe.reader(&tabv_msgs_Status_desc, "/mission/status");
  const std::unique_ptr<Graph> g = start_alone(R"(
clock: sim
components:
  - name: mission
    library: tabv_mission_component
    params: {goals_file: )" + goals +
                                               R"(, start_delay_s: 0.0}
)");
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  ASSERT_TRUE(wait_writer_matched(odom_wr));
  for (dds_entity_t r : {goal_rd, ack_rd, status_rd}) ASSERT_TRUE(wait_reader_matched(r));

  int64_t t_ns = 20'000 * kMs;
  auto state = [](int64_t stamp, double x) {
    tabv_msgs_Odometry m{};
    m.header.stamp_ns = stamp;
    m.p_W = {x, 0.0, 1.0};
    m.q_WB = {1.0, 0.0, 0.0, 0.0};
    m.mode = tabv_msgs_MODE_AERIAL;
    return m;
  };
  auto acked = [&](int64_t stamp) {
    return take_until<tabv_msgs_Clock>(ack_rd, [&](const tabv_msgs_Clock& c) { return c.now_ns == stamp; });
  };
  auto next_goal = [&](std::chrono::milliseconds timeout, tabv_msgs_Goal* out) {
    return take_until<tabv_msgs_Goal>(
        goal_rd,
        [&](const tabv_msgs_Goal& m) {
          *out = m;
          return true;
        },
        timeout);
  };
  clock->set(t_ns);
  auto o = state(t_ns, 0.0);
  ASSERT_GE(dds_write(odom_wr, &o), 0);
  ASSERT_TRUE(acked(t_ns));
  tabv_msgs_Goal goal{};
  ASSERT_TRUE(next_goal(std::chrono::milliseconds(5000), &goal));
  EXPECT_DOUBLE_EQ(goal.p_W.x, 4.0);
  const uint64_t first_id = goal.id;

  int inputs = 0;
  double rejected = 0;
  // At the goal, but bad: if taken, it would reach the goal.
  const std::vector<BadCase<tabv_msgs_Odometry>> bad = {
      {"NaN p_W.y", "p_W.y", [](tabv_msgs_Odometry* m) { m->p_W.y = kNaN; }},
      {"Inf v_W.x", "v_W.x", [](tabv_msgs_Odometry* m) { m->v_W.x = kInf; }},
      {"NaN q_WB.z", "q_WB.z", [](tabv_msgs_Odometry* m) { m->q_WB.z = kNaN; }},
      {"quaternion of norm 3", "q_WB", [](tabv_msgs_Odometry* m) { m->q_WB.w = 3.0; }},
      {"1e9 m position", "p_W.z", [](tabv_msgs_Odometry* m) { m->p_W.z = 1e9; }},
      {"1e6 rad/s rate", "w_B.x", [](tabv_msgs_Odometry* m) { m->w_B.x = 1e6; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [](tabv_msgs_Odometry* m) { m->header.stamp_ns += 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = -100 * kMs; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = 100 * kMs; }},
  };
  for (const auto& b : bad) {
    t_ns += 100 * kMs;  // a check time (multiple of check_period_s)
    clock->set(t_ns);
    o = state(t_ns, 4.0);
    b.spoil(&o);
    ASSERT_GE(dds_write(odom_wr, &o), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "odom rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.level, tabv_msgs_STATUS_WARN) << b.what;
    EXPECT_EQ(s.value("rejected_odom"), ++rejected) << b.what;
    if (b.field != "header.stamp_ns") {
      EXPECT_TRUE(acked(t_ns)) << b.what << ": the check was not acknowledged";
    }
    // A good state away from the goal is checked and acknowledged; the goal is still the first.
    t_ns += 100 * kMs;
    clock->set(t_ns);
    o = state(t_ns, 0.0);
    ASSERT_GE(dds_write(odom_wr, &o), 0);
    ASSERT_TRUE(acked(t_ns)) << b.what;
    ++inputs;
  }
  EXPECT_FALSE(next_goal(std::chrono::milliseconds(0), &goal)) << "a bad state changed the goal to " << goal.id;
  // A good state at the goal reaches it: the second goal goes out.
  t_ns += 100 * kMs;
  clock->set(t_ns);
  o = state(t_ns, 4.0);
  ASSERT_GE(dds_write(odom_wr, &o), 0);
  ASSERT_TRUE(acked(t_ns));
  ASSERT_TRUE(next_goal(std::chrono::milliseconds(5000), &goal));
  EXPECT_GT(goal.id, first_id);
  EXPECT_DOUBLE_EQ(goal.p_W.x, 8.0);
  std::printf("mission: %d bad inputs tried (odom %zu)\n", inputs, bad.size());
  g->stop();
  std::remove(goals.c_str());
}

}  // namespace
}  // namespace tabv::test
