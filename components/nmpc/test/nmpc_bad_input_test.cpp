// Bad input on each input of the NMPC component (alone in a sim-time graph whose clock the test
// sets), written from a DDS participant of the test: every sample is rejected with a status that
// names the topic and the field, the command stays the hover command of the good plan in force
// (a rejected odometry sample is still answered, from the last good state), and a good sample
// afterwards is answered with the good plan (fallback none).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bad_input.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

constexpr int64_t kMs = 1'000'000;

TEST(NmpcBadInput, RejectsBadOdometryAndTrajectoriesAndKeepsHovering) {
  Probe probe("/test_nmpc_bad_input");
  const dds_entity_t odom_wr = probe.writer(&tabv_msgs_Odometry_desc, "/odom");
  const dds_entity_t traj_wr = probe.writer(&tabv_msgs_Trajectory_desc, "/trajectory", true);
  const dds_entity_t cmd_rd = probe.reader(&tabv_msgs_ControlCommand_desc, "/control_cmd");
  const dds_entity_t status_rd = probe.reader(&tabv_msgs_Status_desc, "/nmpc/status");
  const std::unique_ptr<Graph> g = start_alone(R"(
clock: sim
components:
  - name: nmpc
    library: tabv_nmpc_component
    params: {status_period_s: 0.001}
)");
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  ASSERT_TRUE(wait_writer_matched(odom_wr));
  ASSERT_TRUE(wait_writer_matched(traj_wr));
  ASSERT_TRUE(wait_reader_matched(cmd_rd));
  ASSERT_TRUE(wait_reader_matched(status_rd));

  const double hover_N = model::VehicleParams{}.hover_thrust_N();
  Message<tabv_msgs_Trajectory> traj;
  hover_trajectory(&traj);
  ASSERT_GE(dds_write(traj_wr, &*traj), 0);

  int64_t t_ns = 20'000 * kMs;  // 20 s, so that the far past (10 s behind) is not negative
  tabv_msgs_Odometry odom;
  // A good state at t_ns; returns the command answering it (stamped t_ns).
  auto answer = [&](const tabv_msgs_Odometry& m, tabv_msgs_ControlCommand* out) {
    clock->set(t_ns);
    EXPECT_GE(dds_write(odom_wr, &m), 0);
    return take_until<tabv_msgs_ControlCommand>(cmd_rd, [&](const tabv_msgs_ControlCommand& c) {
      *out = c;
      return c.header.stamp_ns == m.header.stamp_ns;
    });
  };
  auto expect_hover = [&](const tabv_msgs_ControlCommand& c, const std::string& what) {
    EXPECT_TRUE(std::isfinite(c.thrust_N) && std::isfinite(c.torque_B.x) && std::isfinite(c.torque_B.y) &&
                std::isfinite(c.torque_B.z))
        << what;
    EXPECT_NEAR(c.thrust_N, hover_N, 0.05 * hover_N) << what;
    EXPECT_LT(std::abs(c.torque_B.x) + std::abs(c.torque_B.y) + std::abs(c.torque_B.z), 0.05) << what;
  };
  // The good plan is in force: a good state is answered with fallback none.
  auto expect_tracking = [&](const std::string& what) {
    t_ns += 5 * kMs;
    hover_odometry(t_ns, &odom);
    tabv_msgs_ControlCommand c{};
    ASSERT_TRUE(answer(odom, &c)) << what << ": no command for a good state";
    expect_hover(c, what);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "fallback", &s, t_ns)) << what;
    EXPECT_EQ(s.value("fallback"), 0.0) << what << ": " << s.message;
  };
  expect_tracking("before the bad input");

  int inputs = 0;
  double rejected_odom = 0;
  // Bad odometry with a good stamp: rejected, the tick answered from the last good state.
  const std::vector<BadCase<tabv_msgs_Odometry>> bad_fields = {
      {"NaN p_W.x", "p_W.x", [](tabv_msgs_Odometry* m) { m->p_W.x = kNaN; }},
      {"Inf v_W.z", "v_W.z", [](tabv_msgs_Odometry* m) { m->v_W.z = kInf; }},
      {"-Inf w_B.y", "w_B.y", [](tabv_msgs_Odometry* m) { m->w_B.y = -kInf; }},
      {"NaN q_WB.w", "q_WB.w", [](tabv_msgs_Odometry* m) { m->q_WB.w = kNaN; }},
      {"zero quaternion", "q_WB",
       [](tabv_msgs_Odometry* m) {
         m->q_WB = {0, 0, 0, 0};
       }},
      {"1e9 m position", "p_W.z", [](tabv_msgs_Odometry* m) { m->p_W.z = 1e9; }},
      {"1e6 m/s velocity", "v_W.x", [](tabv_msgs_Odometry* m) { m->v_W.x = 1e6; }},
      {"1e6 rad/s rate", "w_B.z", [](tabv_msgs_Odometry* m) { m->w_B.z = 1e6; }},
  };
  for (const auto& b : bad_fields) {
    t_ns += 5 * kMs;
    hover_odometry(t_ns, &odom);
    b.spoil(&odom);
    tabv_msgs_ControlCommand c{};
    clock->set(t_ns);
    ASSERT_GE(dds_write(odom_wr, &odom), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "odom rejected: " + b.field, &s)) << b.what << ": no rejection on status";
    EXPECT_EQ(s.level, tabv_msgs_STATUS_WARN) << b.what;
    EXPECT_EQ(s.value("rejected_odom"), ++rejected_odom) << b.what;
    ASSERT_TRUE(take_until<tabv_msgs_ControlCommand>(cmd_rd,
                                                     [&](const tabv_msgs_ControlCommand& m) {
                                                       c = m;
                                                       return m.header.stamp_ns == t_ns;
                                                     }))
        << b.what << ": the tick was not answered";
    expect_hover(c, b.what);
    ++inputs;
  }
  // Bad stamps: rejected, no answer for that time; the next good state is answered.
  const std::vector<BadCase<tabv_msgs_Odometry>> bad_stamps = {
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](tabv_msgs_Odometry* m) { m->header.stamp_ns = t_ns + 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = -5 * kMs; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = 5 * kMs; }},
  };
  for (const auto& b : bad_stamps) {
    hover_odometry(t_ns, &odom);
    b.spoil(&odom);
    ASSERT_GE(dds_write(odom_wr, &odom), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "odom rejected: " + b.field, &s)) << b.what << ": no rejection on status";
    EXPECT_EQ(s.value("rejected_odom"), ++rejected_odom) << b.what;
    expect_tracking(b.what);  // the command answering the next good state is the first one after it
    ++inputs;
  }

  // Bad trajectories: rejected; the hover plan stays in force.
  double rejected_traj = 0;
  const std::vector<BadCase<Message<tabv_msgs_Trajectory>>> bad_plans = {
      {"no pieces", "pieces is empty", [](Message<tabv_msgs_Trajectory>* t) { resize_sequence((*t)->pieces, 0); }},
      {"1001 pieces", "pieces has 1001", [](Message<tabv_msgs_Trajectory>* t) { hover_trajectory(t, 1001); }},
      {"NaN coefficient", "pieces[0].coeffs[0].z",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].coeffs[0].z = kNaN; }},
      {"Inf duration", "pieces[0].duration_s",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].duration_s = kInf; }},
      {"1e9 coefficient", "pieces[0].coeffs[2].x",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].coeffs[2].x = 1e9; }},
      {"1e9 m position", "pieces[0].coeffs[0].x",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].coeffs[0].x = 1e9; }},
      {"NaN yaw", "yaw_rad", [](Message<tabv_msgs_Trajectory>* t) { (*t)->yaw_rad = kNaN; }},
      {"negative start time", "start_time_ns", [](Message<tabv_msgs_Trajectory>* t) { (*t)->start_time_ns = -1; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](Message<tabv_msgs_Trajectory>* t) { (*t)->header.stamp_ns = t_ns + 1'000'000 * kMs; }},
      {"direction 0", "direction", [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].direction = 0; }},
  };
  for (const auto& b : bad_plans) {
    Message<tabv_msgs_Trajectory> bad;
    hover_trajectory(&bad);
    b.spoil(&bad);
    ASSERT_GE(dds_write(traj_wr, &*bad), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "trajectory rejected: ", &s)) << b.what << ": no rejection on status";
    EXPECT_NE(s.message.find(b.field), std::string::npos) << b.what << ": " << s.message;
    EXPECT_EQ(s.value("rejected_trajectory"), ++rejected_traj) << b.what;
    expect_tracking(b.what);
    ++inputs;
  }
  std::printf("nmpc: %d bad inputs tried (odom %zu, trajectory %zu)\n", inputs, bad_fields.size() + bad_stamps.size(),
              bad_plans.size());
  g->stop();
}

}  // namespace
}  // namespace tabv::test
