// The plant against closed-form physics: free fall, hover, driving on the ground (forward
// acceleration with rolling resistance, no lateral slip in a turn, yaw on the ground, lift-off,
// landing), motor time constants, disturbances and plant mismatch.
#include <gtest/gtest.h>

#include <cmath>

#include "tabv/sim/simulator.hpp"
#include "test_util.hpp"

namespace tabv::sim {
namespace {

using test::AttitudeHold;
using test::quiet_params;

constexpr double kDt = 0.001;

long steps_for(double seconds) { return std::lround(seconds / kDt); }

// Spin inertia of one wheel over r^2: the extra inertial mass a rolling wheel adds (uniform disc).
double wheel_rolling_mass(const SimParams& p) { return 0.5 * p.wheel_mass_kg; }

TEST(Physics, FreeFallFollowsClosedForm) {
  const model::VehicleParams v;
  const double z0 = 20.0;
  InitialState init;
  init.p_W = Eigen::Vector3d(1.0, -2.0, z0);
  Simulator sim(v, quiet_params(), World(), 1, init);
  double worst = 0.0;
  for (long k = 0; k < steps_for(1.0); ++k) {
    sim.step();
    const double t = sim.time_s();
    const Eigen::Vector3d& p = sim.true_state().p_W;
    worst = std::max(worst, std::abs(p.z() - (z0 - 0.5 * v.gravity_mps2 * t * t)));
    ASSERT_NEAR(p.x(), 1.0, 1e-12);
    ASSERT_NEAR(p.y(), -2.0, 1e-12);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(sim.true_state().v_W.z(), -v.gravity_mps2 * 1.0, 1e-6);
  // In free fall the accelerometer measures no specific force.
  EXPECT_LT(sim.imu().accel_B.norm(), 1e-6);
}

TEST(Physics, HoverThrustsHoldPosition) {
  const model::VehicleParams v;
  const Eigen::Vector3d p0(0.5, 0.5, 1.5);
  Simulator sim(v, quiet_params(), World(), 1, InitialState::hovering(v, p0, 0.6));
  // Thrusts allocating T = m g and zero torque (paper eq. 3): m g / 4 on every rotor.
  const model::Allocation allocation(v);
  const Eigen::Vector4d t = allocation.thrusts_from_wrench_unlimited(Eigen::Vector4d(v.hover_thrust_N(), 0, 0, 0));
  sim.set_rotor_thrust_command({t[0], t[1], t[2], t[3]});
  double worst = 0.0;
  for (long k = 0; k < steps_for(2.0); ++k) {
    sim.step();
    worst = std::max(worst, (sim.true_state().p_W - p0).norm());
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_NEAR(sim.imu().accel_B.z(), v.gravity_mps2, 1e-6);
}

TEST(Physics, GroundForwardAccelerationMatchesThrustLessRollingResistance) {
  const model::VehicleParams v;
  const SimParams p = quiet_params();
  Simulator sim(v, p, World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  const AttitudeHold hold(v);
  const double thrust = 0.5 * v.hover_thrust_N();
  const double pitch = 0.15;
  double v0 = 0.0;
  double t0 = 0.0;
  for (long k = 0; k < steps_for(2.0); ++k) {
    sim.set_rotor_thrust_command(hold.command(sim.true_state(), thrust, pitch, 0.0));
    sim.step();
    if (k == steps_for(0.5)) {
      v0 = test::velocity_B(sim.true_state()).x();
      t0 = sim.time_s();
    }
    if (sim.time_s() > 0.05) {  // after settling
      ASSERT_TRUE(sim.true_state().on_ground);
    }
  }
  EXPECT_NEAR(test::pitch_of(sim.true_state().q_WB), pitch, 2e-3);
  const double measured = (test::velocity_B(sim.true_state()).x() - v0) / (sim.time_s() - t0);
  // Independent reference: thrust component along the ground less C_rr F_n, with F_n from the
  // vertical balance; the rolling wheels' spin inertia adds to the translational inertia.
  const double normal = v.hover_thrust_N() - thrust * std::cos(pitch);
  const double expected =
      (thrust * std::sin(pitch) - v.rolling_resistance_coeff * normal) / (v.mass_kg + 2.0 * wheel_rolling_mass(p));
  EXPECT_NEAR(measured, expected, 0.05 * expected);
  // The normal force the plant reports agrees with the balance too.
  const auto& fn = sim.true_state().wheel_normal_force_N;
  EXPECT_NEAR(fn[0] + fn[1], normal, 0.02 * normal);
}

TEST(Physics, TurningOnTheGroundHasNoLateralSlip) {
  const model::VehicleParams v;
  InitialState init = InitialState::on_ground(v, 0.0, 0.0, 0.0);
  init.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  init.w_B = Eigen::Vector3d(0.0, 0.0, 1.0);
  init.rotor_thrust_N.fill(0.125 * v.hover_thrust_N());
  Simulator sim(v, quiet_params(), World(), 1, init);
  const AttitudeHold hold(v);
  const double thrust = 0.5 * v.hover_thrust_N();
  // Rolling resistance balance: T sin(theta) = C_rr (m g - T cos(theta)), plus a speed loop.
  const double pitch0 = v.rolling_resistance_coeff * (v.hover_thrust_N() - thrust) / thrust;
  double worst_slip = 0.0;
  double speed_sum = 0.0;
  double rate_sum = 0.0;
  int n = 0;
  for (long k = 0; k < steps_for(3.0); ++k) {
    const TrueState& x = sim.true_state();
    const double speed = test::velocity_B(x).x();
    sim.set_rotor_thrust_command(hold.command(x, thrust, pitch0 + 0.3 * (1.0 - speed), 1.0));
    sim.step();
    if (sim.time_s() > 0.5) {
      worst_slip = std::max(worst_slip, std::abs(test::velocity_B(sim.true_state()).y()));
      speed_sum += test::velocity_B(sim.true_state()).x();
      rate_sum += sim.true_state().w_B.z();
      ++n;
    }
    if (sim.time_s() > 0.05) {  // after settling
      ASSERT_TRUE(sim.true_state().on_ground);
    }
  }
  EXPECT_NEAR(speed_sum / n, 1.0, 0.1);
  EXPECT_NEAR(rate_sum / n, 1.0, 0.1);
  EXPECT_LT(worst_slip, 0.01);
}

TEST(Physics, YawTorqueTurnsTheVehicleOnTheGround) {
  const model::VehicleParams v;
  const SimParams p = quiet_params();
  Simulator sim(v, p, World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  const AttitudeHold hold(v);
  const double thrust = 0.7 * v.hover_thrust_N();
  const double tau_z = 0.05;
  double r0 = 0.0;
  double t0 = 0.0;
  for (long k = 0; k < steps_for(1.0); ++k) {
    sim.set_rotor_thrust_command(hold.command(sim.true_state(), thrust, 0.0, 0.0, 0.0, &tau_z));
    sim.step();
    if (k == steps_for(0.3)) {
      r0 = sim.true_state().w_B.z();
      t0 = sim.time_s();
    }
  }
  const double alpha = (sim.true_state().w_B.z() - r0) / (sim.time_s() - t0);
  // Wheels roll in opposite directions at r_z w / 2: each resists with C_rr F_n at lever w / 2,
  // and their spin inertia adds 2 (I_w / r^2) (w / 2)^2 to the yaw inertia.
  const double half_track = 0.5 * v.track_width_m;
  const double normal = v.hover_thrust_N() - thrust;
  const double resisting = v.rolling_resistance_coeff * normal * half_track;
  const double inertia = v.inertia_diag_kgm2.z() + 2.0 * wheel_rolling_mass(p) * half_track * half_track;
  const double expected = (tau_z - resisting) / inertia;
  EXPECT_GT(sim.true_state().w_B.z(), 1.0);
  EXPECT_NEAR(alpha, expected, 0.05 * expected);
  // Turning on the spot: the axle centre stays put.
  EXPECT_LT(sim.true_state().p_W.head<2>().norm(), 0.01);
  EXPECT_TRUE(sim.true_state().on_ground);
}

// Ramps the collective thrust at a fixed pitch and returns T cos(pitch) when the wheels unload.
double lift_off_vertical_thrust(double pitch) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::on_ground(v, 0.0, 0.0, 0.0));
  const AttitudeHold hold(v);
  // Settle at the pitch with 85 % of the lift-off thrust, then ramp by 5 % of it per second.
  const double lift = v.hover_thrust_N() / std::cos(pitch);
  for (long k = 0; k < steps_for(4.0); ++k) {
    const double t = sim.time_s();
    const double thrust = lift * (0.85 + 0.05 * std::max(0.0, t - 0.5));
    sim.set_rotor_thrust_command(hold.command(sim.true_state(), thrust, pitch, 0.0));
    sim.step();
    const TrueState& x = sim.true_state();
    // Lift-off: both wheels have lost contact (no normal force at all).
    if (t > 0.5 && x.wheel_normal_force_N[0] == 0.0 && x.wheel_normal_force_N[1] == 0.0) {
      double applied = 0.0;
      for (double ti : x.rotor_thrust_N) applied += ti;
      const Eigen::Vector3d z_B = x.q_WB * Eigen::Vector3d::UnitZ();
      return applied * z_B.z();
    }
  }
  return -1.0;
}

TEST(Physics, LiftsOffWhenVerticalThrustExceedsWeight) {
  const model::VehicleParams v;
  for (double pitch : {0.0, 0.2}) {
    const double vertical = lift_off_vertical_thrust(pitch);
    ASSERT_GT(vertical, 0.0) << "no lift-off at pitch " << pitch;
    EXPECT_NEAR(vertical, v.hover_thrust_N(), 0.01 * v.hover_thrust_N()) << "pitch " << pitch;
  }
}

TEST(Physics, LandingAtHalfMetrePerSecondDoesNotBounce) {
  const model::VehicleParams v;
  InitialState init = InitialState::hovering(v, Eigen::Vector3d(0.0, 0.0, v.contact_height_m() + 0.1), 0.0);
  init.v_W = Eigen::Vector3d(0.0, 0.0, -0.5);
  Simulator sim(v, quiet_params(), World(), 1, init);
  const AttitudeHold hold(v);
  const double thrust = v.hover_thrust_N();  // keeps descending at 0.5 m/s until touchdown
  double touchdown = -1.0;
  double z_max_after = -1.0;
  for (long k = 0; k < steps_for(2.0); ++k) {
    const TrueState& x = sim.true_state();
    // After touchdown, keep 60 % of the weight on the rotors (a controller would reduce thrust).
    const double t_cmd = touchdown >= 0.0 ? 0.6 * thrust : thrust;
    sim.set_rotor_thrust_command(hold.command(x, t_cmd, 0.0, 0.0));
    sim.step();
    if (touchdown < 0.0 && sim.true_state().on_ground) touchdown = sim.time_s();
    if (touchdown >= 0.0) z_max_after = std::max(z_max_after, sim.true_state().p_W.z());
  }
  ASSERT_GT(touchdown, 0.0);
  EXPECT_NEAR(touchdown, 0.1 / 0.5, 0.02);
  const TrueState& x = sim.true_state();
  EXPECT_TRUE(x.on_ground);
  EXPECT_LT(std::abs(x.v_W.z()), 0.01);
  EXPECT_NEAR(x.p_W.z(), v.contact_height_m(), 0.005);  // resting on the wheels
  EXPECT_LT(z_max_after - x.p_W.z(), 0.02);             // no bounce over 2 cm
}

// Time for rotor 1 to cover 63.2 % of a speed step, by linear interpolation of the samples.
double measured_time_constant(Simulator* sim, double thrust_to) {
  const double w0 = sim->true_state().rotor_speed_rpm[0];
  const double w1 = sim->vehicle().rotor_speed_from_thrust_rpm(thrust_to);
  const double level = w0 + (1.0 - std::exp(-1.0)) * (w1 - w0);
  sim->set_rotor_thrust_command({thrust_to, thrust_to, thrust_to, thrust_to});
  const double t_cmd = sim->time_s();
  double prev_t = t_cmd;
  double prev_w = w0;
  for (int k = 0; k < 200; ++k) {
    sim->step();
    // rotor_speeds() holds the speed applied during the last step, stamped at its start.
    const double t = static_cast<double>(sim->rotor_speeds().stamp_ns) * 1e-9;
    const double w = sim->rotor_speeds().speed_rpm[0];
    if ((w - level) * (w1 - w0) >= 0.0) {
      return prev_t + (level - prev_w) / (w - prev_w) * (t - prev_t) - t_cmd;
    }
    prev_t = t;
    prev_w = w;
  }
  return -1.0;
}

TEST(Physics, MotorStepResponseHasTheParameterTimeConstants) {
  model::VehicleParams v;
  v.motor_time_constant_up_s = 0.0125;
  v.motor_time_constant_down_s = 0.025;
  InitialState init = InitialState::on_ground(v, 0.0, 0.0, 0.0);
  init.rotor_thrust_N.fill(1.0);
  Simulator sim(v, quiet_params(), World(), 1, init);
  for (int k = 0; k < 5; ++k) sim.step();
  const double tau_up = measured_time_constant(&sim, 2.0);
  EXPECT_NEAR(tau_up, v.motor_time_constant_up_s, 0.05 * v.motor_time_constant_up_s);
  for (int k = 0; k < 300; ++k) sim.step();
  const double tau_down = measured_time_constant(&sim, 1.0);
  EXPECT_NEAR(tau_down, v.motor_time_constant_down_s, 0.05 * v.motor_time_constant_down_s);
  // Thrust is c_t rpm^2 of the simulated speed.
  const TrueState& x = sim.true_state();
  EXPECT_NEAR(x.rotor_thrust_N[2], v.thrust_coeff_N_per_rpm2 * x.rotor_speed_rpm[2] * x.rotor_speed_rpm[2], 1e-12);
}

TEST(Physics, ExternalForceAndTorqueAccelerateAsNewtonSays) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::hovering(v, {0.0, 0.0, 2.0}, 0.0));
  ExternalDisturbance dist;
  dist.force_W_N.offset = Eigen::Vector3d(0.3, -0.2, 0.0);
  dist.torque_B_Nm.offset = Eigen::Vector3d(0.0, 0.0, 0.004);
  sim.set_external_disturbance(dist);
  for (long k = 0; k < steps_for(0.5); ++k) sim.step();
  const double t = sim.time_s();
  const Eigen::Vector2d expected = 0.5 * dist.force_W_N.offset.head<2>() / v.mass_kg * t * t;
  EXPECT_LT((sim.true_state().p_W.head<2>() - expected).norm(), 0.01 * expected.norm());
  EXPECT_NEAR(sim.true_state().w_B.z(), 0.004 / v.inertia_diag_kgm2.z() * t,
              0.01 * 0.004 / v.inertia_diag_kgm2.z() * t);
  // A profile outside its time window does nothing.
  ExternalDisturbance later;
  later.force_W_N.offset = Eigen::Vector3d(5.0, 0.0, 0.0);
  later.force_W_N.start_s = 100.0;
  sim.set_external_disturbance(later);
  sim.step();  // (the leapfrog velocity estimate needs one step after a force jump)
  const double vx = sim.true_state().v_W.x();
  for (int k = 0; k < 100; ++k) sim.step();
  EXPECT_NEAR(sim.true_state().v_W.x(), vx, 1e-9);
}

TEST(Physics, MassMismatchMakesNominalHoverSink) {
  const model::VehicleParams v;
  SimParams p = quiet_params();
  p.mismatch.mass_scale = 1.1;
  Simulator sim(v, p, World(), 1, InitialState::hovering(v, {0.0, 0.0, 2.0}, 0.0));
  for (long k = 0; k < steps_for(0.5); ++k) sim.step();
  const double a = v.gravity_mps2 * (1.0 / 1.1 - 1.0);  // T = m g (nominal), true mass 1.1 m
  EXPECT_NEAR(sim.true_state().v_W.z(), a * sim.time_s(), 0.01 * std::abs(a * sim.time_s()));
}

TEST(Physics, CentreOfMassOffsetPitchesTheHoveringVehicle) {
  const model::VehicleParams v;
  SimParams p = quiet_params();
  const double d = 0.01;  // true CoM 1 cm ahead of the thrust centre
  p.mismatch.com_offset_B_m = Eigen::Vector3d(d, 0.0, 0.0);
  Simulator sim(v, p, World(), 1, InitialState::hovering(v, {0.0, 0.0, 2.0}, 0.0));
  for (long k = 0; k < steps_for(0.05); ++k) sim.step();
  // Thrust m g acting d behind the CoM: pitch acceleration m g d / Iyy (inertia about the true CoM;
  // the passive wheels spin freely about the axle, so Iyy is the vehicle's inertia without their spin).
  const double expected = v.hover_thrust_N() * d / v.inertia_diag_kgm2.y();
  EXPECT_NEAR(sim.true_state().w_B.y() / sim.time_s(), expected, 0.03 * expected);
}

TEST(Physics, InertiaMismatchChangesRollAcceleration) {
  const model::VehicleParams v;
  SimParams p = quiet_params();
  p.mismatch.inertia_scale = Eigen::Vector3d(1.3, 1.0, 1.0);
  Simulator sim(v, p, World(), 1, InitialState::hovering(v, {0.0, 0.0, 2.0}, 0.0));
  const model::Allocation allocation(v);
  const double tau_x = 0.01;
  const Eigen::Vector4d t = allocation.thrusts_from_wrench_unlimited(Eigen::Vector4d(v.hover_thrust_N(), tau_x, 0, 0));
  sim.set_rotor_thrust_command({t[0], t[1], t[2], t[3]});
  for (int k = 0; k < 300; ++k) sim.step();  // motors settle
  const double w0 = sim.true_state().w_B.x();
  for (int k = 0; k < 50; ++k) sim.step();
  const double alpha = (sim.true_state().w_B.x() - w0) / 0.05;
  const double expected = tau_x / (1.3 * v.inertia_diag_kgm2.x());
  EXPECT_NEAR(alpha, expected, 0.03 * expected);
}

TEST(Physics, PlantMismatchCanChangeMidRunKeepingTheState) {
  const model::VehicleParams v;
  Simulator sim(v, quiet_params(), World(), 1, InitialState::hovering(v, {0.0, 0.0, 2.0}, 0.0));
  for (int k = 0; k < 100; ++k) sim.step();
  const Eigen::Vector3d p_before = sim.true_state().p_W;
  PlantMismatch heavier;
  heavier.mass_scale = 1.2;
  sim.set_plant_mismatch(heavier);
  EXPECT_EQ(sim.true_state().p_W, p_before);
  const double vz0 = sim.true_state().v_W.z();
  for (long k = 0; k < steps_for(0.5); ++k) sim.step();
  const double a = v.gravity_mps2 * (1.0 / 1.2 - 1.0);
  EXPECT_NEAR(sim.true_state().v_W.z() - vz0, a * 0.5, 0.01 * std::abs(a * 0.5));
  PlantMismatch impossible;
  impossible.mass_scale = 0.01;  // lighter than the two wheels
  EXPECT_THROW(sim.set_plant_mismatch(impossible), std::invalid_argument);
  sim.step();  // the old model is still in place
  EXPECT_TRUE(sim.physics_status().ok);
}

}  // namespace
}  // namespace tabv::sim
