// Bad input on each input of the cascaded baseline component (alone in a sim-time graph whose
// clock the test sets), written from a DDS participant of the test: every sample is rejected with a
// status that names the topic and the field, the rotor commands stay those of hovering on the good
// plan in force (a rejected IMU sample with a good stamp is answered with the last rotor command),
// and good samples afterwards are answered.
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

constexpr int64_t kMs = 1'000'000;

TEST(CascadedBadInput, RejectsBadPlansOdometryAndImuAndKeepsHovering) {
  Probe probe("/test_cascaded_bad_input");
  const dds_entity_t traj_wr = probe.writer(&tabv_msgs_Trajectory_desc, "/trajectory", true);
  const dds_entity_t odom_wr = probe.writer(&tabv_msgs_Odometry_desc, "/odom");
  const dds_entity_t imu_wr = probe.writer(&tabv_msgs_Imu_desc, "/imu");
  const dds_entity_t out_rd = probe.reader(&tabv_msgs_RotorThrustCommand_desc, "/rotor_thrust_cmd");
  const dds_entity_t status_rd = probe.reader(&tabv_msgs_Status_desc, "/cascaded/status");
  const std::unique_ptr<Graph> g = start_alone(R"(
clock: sim
components:
  - name: cascaded
    library: tabv_cascaded_component
)");
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  for (dds_entity_t w : {traj_wr, odom_wr, imu_wr}) ASSERT_TRUE(wait_writer_matched(w));
  ASSERT_TRUE(wait_reader_matched(out_rd));
  ASSERT_TRUE(wait_reader_matched(status_rd));

  const model::VehicleParams vehicle;
  const double rotor_N = vehicle.hover_thrust_N() / 4.0;
  Message<tabv_msgs_Trajectory> traj;
  hover_trajectory(&traj);
  ASSERT_GE(dds_write(traj_wr, &*traj), 0);

  int64_t t_ns = 20'000 * kMs;
  auto good_imu = [&](int64_t stamp) { return level_imu(stamp, vehicle.gravity_mps2); };
  auto expect_hover_answer = [&](int64_t stamp, const std::string& what) {
    expect_rotor_answer(out_rd, stamp, rotor_N, what);
  };
  auto good_step = [&](const std::string& what) {
    t_ns += kMs;
    clock->set(t_ns);
    tabv_msgs_Odometry o;
    hover_odometry(t_ns, &o);
    const auto m = good_imu(t_ns);
    ASSERT_GE(dds_write(odom_wr, &o), 0);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    expect_hover_answer(t_ns, what);
  };
  for (int i = 0; i < 50; ++i) good_step("before the bad input");

  int inputs = 0;
  double rejected = 0;
  const std::vector<BadCase<tabv_msgs_Odometry>> bad_odom = {
      {"NaN p_W.x", "p_W.x", [](tabv_msgs_Odometry* m) { m->p_W.x = kNaN; }},
      {"Inf v_W.y", "v_W.y", [](tabv_msgs_Odometry* m) { m->v_W.y = kInf; }},
      {"NaN w_B.x", "w_B.x", [](tabv_msgs_Odometry* m) { m->w_B.x = kNaN; }},
      {"zero quaternion", "q_WB",
       [](tabv_msgs_Odometry* m) {
         m->q_WB = {0, 0, 0, 0};
       }},
      {"1e9 m position", "p_W.z", [](tabv_msgs_Odometry* m) { m->p_W.z = 1e9; }},
      {"1e6 m/s velocity", "v_W.z", [](tabv_msgs_Odometry* m) { m->v_W.z = -1e6; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [](tabv_msgs_Odometry* m) {
         m->header.stamp_ns += 1'000'000 * kMs;
         m->p_W.z = 0.0;  // 1 m below the plan: would show in the thrust
       }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = -1; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_Odometry* m) { m->header.stamp_ns = kMs; }},
  };
  for (const auto& b : bad_odom) {
    t_ns += kMs;
    clock->set(t_ns);
    tabv_msgs_Odometry o;
    hover_odometry(t_ns, &o);
    b.spoil(&o);
    ASSERT_GE(dds_write(odom_wr, &o), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "odom rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.level, tabv_msgs_STATUS_WARN);
    EXPECT_EQ(s.value("rejected_odom"), ++rejected) << b.what;
    const auto m = good_imu(t_ns);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    expect_hover_answer(t_ns, b.what);
    good_step(b.what);
    ++inputs;
  }
  rejected = 0;
  const std::vector<BadCase<tabv_msgs_Imu>> bad_imu = {
      {"NaN gyro", "gyro_B.z", [](tabv_msgs_Imu* m) { m->gyro_B.z = kNaN; }},
      {"Inf accel", "accel_B.y", [](tabv_msgs_Imu* m) { m->accel_B.y = -kInf; }},
      {"1e6 rad/s gyro", "gyro_B.x", [](tabv_msgs_Imu* m) { m->gyro_B.x = 1e6; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [](tabv_msgs_Imu* m) { m->header.stamp_ns += 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_Imu* m) { m->header.stamp_ns = -1; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_Imu* m) { m->header.stamp_ns = kMs; }},
  };
  for (const auto& b : bad_imu) {
    t_ns += kMs;
    clock->set(t_ns);
    auto m = good_imu(t_ns);
    b.spoil(&m);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "imu rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.value("rejected_imu"), ++rejected) << b.what;
    if (b.field != "header.stamp_ns") expect_hover_answer(t_ns, b.what);
    good_step(b.what);
    ++inputs;
  }
  rejected = 0;
  const std::vector<BadCase<Message<tabv_msgs_Trajectory>>> bad_plans = {
      {"no pieces", "pieces is empty", [](Message<tabv_msgs_Trajectory>* t) { resize_sequence((*t)->pieces, 0); }},
      {"1001 pieces", "pieces has 1001", [](Message<tabv_msgs_Trajectory>* t) { hover_trajectory(t, 1001); }},
      {"NaN coefficient", "pieces[0].coeffs[1].y",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].coeffs[1].y = kNaN; }},
      {"zero duration", "pieces[0].duration_s",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].duration_s = 0.0; }},
      {"1e9 m position", "pieces[0].coeffs[0].z",
       [](Message<tabv_msgs_Trajectory>* t) { (*t)->pieces._buffer[0].coeffs[0].z = 1e9; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](Message<tabv_msgs_Trajectory>* t) {
         (*t)->header.stamp_ns = t_ns + 1'000'000 * kMs;
         (*t)->pieces._buffer[0].coeffs[0].z = 3.0;  // 2 m above: would show in the thrust
       }},
  };
  for (const auto& b : bad_plans) {
    Message<tabv_msgs_Trajectory> bad;
    hover_trajectory(&bad);
    b.spoil(&bad);
    ASSERT_GE(dds_write(traj_wr, &*bad), 0);
    good_step(b.what);  // the odometry poll takes the plan first
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "trajectory rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.value("rejected_trajectory"), ++rejected) << b.what;
    good_step(b.what);
    ++inputs;
  }
  std::printf("cascaded: %d bad inputs tried (odom %zu, imu %zu, trajectory %zu)\n", inputs, bad_odom.size(),
              bad_imu.size(), bad_plans.size());
  g->stop();
}

}  // namespace
}  // namespace tabv::test
