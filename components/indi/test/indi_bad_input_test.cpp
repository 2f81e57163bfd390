// Bad input on each input of the INDI component (alone in a sim-time graph whose clock the test
// sets), written from a DDS participant of the test: every sample is rejected with a status that
// names the topic and the field, the rotor command stays the hover command of the last good
// control command (a rejected IMU sample with a good stamp is answered with the last rotor
// command), and a good sample afterwards is answered.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bad_input.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/graph.hpp"

namespace tabv::test {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(IndiBadInput, RejectsBadCommandsSpeedsAndImuAndKeepsTheHoverCommand) {
  Probe probe("/test_indi_bad_input");
  const dds_entity_t cmd_wr = probe.writer(&tabv_msgs_ControlCommand_desc, "/control_cmd");
  const dds_entity_t speed_wr = probe.writer(&tabv_msgs_RotorSpeeds_desc, "/rotor_speed");
  const dds_entity_t imu_wr = probe.writer(&tabv_msgs_Imu_desc, "/imu");
  const dds_entity_t out_rd = probe.reader(&tabv_msgs_RotorThrustCommand_desc, "/rotor_thrust_cmd");
  const dds_entity_t status_rd = probe.reader(&tabv_msgs_Status_desc, "/indi/status");
  const std::unique_ptr<Graph> g = start_alone(R"(
clock: sim
components:
  - name: indi
    library: tabv_indi_component
)");
  SimClock* clock = g->sim_clock();
  ASSERT_NE(clock, nullptr);
  for (dds_entity_t w : {cmd_wr, speed_wr, imu_wr}) ASSERT_TRUE(wait_writer_matched(w));
  ASSERT_TRUE(wait_reader_matched(out_rd));
  ASSERT_TRUE(wait_reader_matched(status_rd));

  const model::VehicleParams vehicle;
  const double rotor_N = vehicle.hover_thrust_N() / 4.0;
  int64_t t_ns = 20'000 * kMs;
  auto good_cmd = [&](int64_t stamp) {
    tabv_msgs_ControlCommand c{};
    c.header.stamp_ns = stamp;
    c.thrust_N = vehicle.hover_thrust_N();
    c.mode = tabv_msgs_MODE_AERIAL;
    return c;
  };
  auto good_speed = [&](int64_t stamp) {
    tabv_msgs_RotorSpeeds s{};
    s.header.stamp_ns = stamp;
    for (double& r : s.speed_rpm) r = std::sqrt(rotor_N / vehicle.thrust_coeff_N_per_rpm2);
    return s;
  };
  auto good_imu = [&](int64_t stamp) { return level_imu(stamp, vehicle.gravity_mps2); };
  auto expect_hover_answer = [&](int64_t stamp, const std::string& what) {
    expect_rotor_answer(out_rd, stamp, rotor_N, what);
  };
  // One good step: command, speeds and IMU at the next millisecond, answered with hover.
  auto good_step = [&](const std::string& what) {
    t_ns += kMs;
    clock->set(t_ns);
    const auto c = good_cmd(t_ns);
    const auto s = good_speed(t_ns);
    const auto m = good_imu(t_ns);
    ASSERT_GE(dds_write(cmd_wr, &c), 0);
    ASSERT_GE(dds_write(speed_wr, &s), 0);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    expect_hover_answer(t_ns, what);
  };
  for (int i = 0; i < 50; ++i) good_step("before the bad input");  // the filters settle

  int inputs = 0;
  double rejected = 0;
  // control_cmd: the last good command stays in force.
  const std::vector<BadCase<tabv_msgs_ControlCommand>> bad_cmds = {
      {"NaN thrust", "thrust_N", [](tabv_msgs_ControlCommand* c) { c->thrust_N = kNaN; }},
      {"1e6 N thrust", "thrust_N", [](tabv_msgs_ControlCommand* c) { c->thrust_N = 1e6; }},
      {"negative thrust", "thrust_N", [](tabv_msgs_ControlCommand* c) { c->thrust_N = -5.0; }},
      {"Inf torque", "torque_B.y", [](tabv_msgs_ControlCommand* c) { c->torque_B.y = kInf; }},
      {"1e6 N m torque", "torque_B.x", [](tabv_msgs_ControlCommand* c) { c->torque_B.x = 1e6; }},
      {"1e9 rad/s^2 alpha", "alpha_B.z", [](tabv_msgs_ControlCommand* c) { c->alpha_B.z = 1e9; }},
      {"NaN alpha", "alpha_B.x", [](tabv_msgs_ControlCommand* c) { c->alpha_B.x = kNaN; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [&](tabv_msgs_ControlCommand* c) { c->header.stamp_ns += 1'000'000 * kMs; }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_ControlCommand* c) { c->header.stamp_ns = -1; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_ControlCommand* c) { c->header.stamp_ns = kMs; }},
  };
  for (const auto& b : bad_cmds) {
    t_ns += kMs;
    clock->set(t_ns);
    auto c = good_cmd(t_ns);
    c.thrust_N *= 1.5;  // would show in the rotor commands if it were taken
    b.spoil(&c);
    ASSERT_GE(dds_write(cmd_wr, &c), 0);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "control_cmd rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.level, tabv_msgs_STATUS_WARN);
    EXPECT_EQ(s.value("rejected_control_cmd"), ++rejected) << b.what;
    const auto sp = good_speed(t_ns);
    const auto m = good_imu(t_ns);
    ASSERT_GE(dds_write(speed_wr, &sp), 0);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    expect_hover_answer(t_ns, b.what);
    good_step(b.what);
    ++inputs;
  }
  // rotor_speed (read when an IMU sample is answered): the last good speeds stay.
  rejected = 0;
  const std::vector<BadCase<tabv_msgs_RotorSpeeds>> bad_speeds = {
      {"NaN speed", "speed_rpm[0]", [](tabv_msgs_RotorSpeeds* s) { s->speed_rpm[0] = kNaN; }},
      {"Inf speed", "speed_rpm[2]", [](tabv_msgs_RotorSpeeds* s) { s->speed_rpm[2] = kInf; }},
      {"1e9 rpm", "speed_rpm[3]", [](tabv_msgs_RotorSpeeds* s) { s->speed_rpm[3] = 1e9; }},
      {"stamp 1000 s in the future", "header.stamp_ns",
       [](tabv_msgs_RotorSpeeds* s) {
         s->header.stamp_ns += 1'000'000 * kMs;
         s->speed_rpm[1] = 0.0;
       }},
      {"negative stamp", "header.stamp_ns", [](tabv_msgs_RotorSpeeds* s) { s->header.stamp_ns = -1; }},
      {"stamp 20 s in the past", "header.stamp_ns", [](tabv_msgs_RotorSpeeds* s) { s->header.stamp_ns = kMs; }},
  };
  for (const auto& b : bad_speeds) {
    t_ns += kMs;
    clock->set(t_ns);
    const auto c = good_cmd(t_ns);
    auto sp = good_speed(t_ns);
    b.spoil(&sp);
    const auto m = good_imu(t_ns);
    ASSERT_GE(dds_write(cmd_wr, &c), 0);
    ASSERT_GE(dds_write(speed_wr, &sp), 0);
    ASSERT_GE(dds_write(imu_wr, &m), 0);
    expect_hover_answer(t_ns, b.what);
    StatusSample s;
    ASSERT_TRUE(wait_status(status_rd, "rotor_speed rejected: " + b.field, &s)) << b.what;
    EXPECT_EQ(s.value("rejected_rotor_speed"), ++rejected) << b.what;
    good_step(b.what);
    ++inputs;
  }
  // imu: a bad measurement with a good stamp is answered with the last rotor command; a bad stamp
  // is not answered at all (the next good sample is).
  rejected = 0;
  const std::vector<BadCase<tabv_msgs_Imu>> bad_imu = {
      {"NaN gyro", "gyro_B.x", [](tabv_msgs_Imu* m) { m->gyro_B.x = kNaN; }},
      {"Inf accel", "accel_B.z", [](tabv_msgs_Imu* m) { m->accel_B.z = kInf; }},
      {"1e6 rad/s gyro", "gyro_B.y", [](tabv_msgs_Imu* m) { m->gyro_B.y = 1e6; }},
      {"1e9 m/s^2 accel", "accel_B.x", [](tabv_msgs_Imu* m) { m->accel_B.x = 1e9; }},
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
  std::printf("indi: %d bad inputs tried (control_cmd %zu, rotor_speed %zu, imu %zu)\n", inputs, bad_cmds.size(),
              bad_speeds.size(), bad_imu.size());
  g->stop();
}

}  // namespace
}  // namespace tabv::test
