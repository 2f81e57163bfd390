// INDI core against hand-computed references (eqs. 34 and 37), test-local rigid-body plants, the
// terrestrial policy, pass-through, and the safe handling of stale and non-finite inputs.
#include "tabv/indi/indi.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

#include <gtest/gtest.h>
#include "tabv/testing/allocation_counter.hpp"

namespace tabv::indi {
using ::tabv::testing::g_allocations;
using ::tabv::testing::g_counting;
namespace {

using model::Mode;
using model::VehicleParams;

constexpr double kDt = 0.001;

// Paper eq. 3 written out (independent of model::Allocation): torque of rotor thrusts t1..t4.
Eigen::Vector3d TorqueOfThrusts(const VehicleParams& v, const Eigen::Vector4d& t) {
  const double l = v.arm_length_m / std::sqrt(2.0);
  const double kappa = v.torque_coeff_Nm_per_rpm2 / v.thrust_coeff_N_per_rpm2;
  return {l * (-t[0] + t[1] + t[2] - t[3]), l * (-t[0] + t[1] - t[2] + t[3]), kappa * (-t[0] - t[1] + t[2] + t[3])};
}

std::array<double, 4> SpeedsOf(const VehicleParams& v, const Eigen::Vector4d& t) {
  std::array<double, 4> rpm{};
  for (int i = 0; i < 4; ++i)
    rpm[static_cast<std::size_t>(i)] = std::sqrt(std::max(t[i], 0.0) / v.thrust_coeff_N_per_rpm2);
  return rpm;
}

Eigen::Vector4d ToVector(const std::array<double, 4>& a) { return {a[0], a[1], a[2], a[3]}; }

IndiMeasurement Measure(double t_s, const Eigen::Vector3d& gyro, const std::array<double, 4>& rpm) {
  IndiMeasurement m;
  m.t_s = t_s;
  m.gyro_B_radps = gyro;
  m.rotor_speed_rpm = rpm;
  m.rotor_speed_stamp_s = t_s;
  return m;
}

// Rigid body with first-order rotor lag, integrated with RK4 (independent of the INDI code).
struct IdealPlant {
  VehicleParams vehicle;
  Eigen::Vector3d inertia;  // plant inertia (may differ from the vehicle's)
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector4d thrust;  // actual rotor thrusts
  Eigen::Vector3d external_torque = Eigen::Vector3d::Zero();
  double motor_tau_s = 0.02;
  bool roll_locked = false;  // the ground holds roll: w_x = 0

  explicit IdealPlant(const VehicleParams& v)
      : vehicle(v), inertia(v.inertia_diag_kgm2), thrust(Eigen::Vector4d::Constant(v.hover_thrust_N() / 4)) {}

  Eigen::Vector3d Acceleration(const Eigen::Vector3d& omega) const {
    const Eigen::Vector3d tau =
        TorqueOfThrusts(vehicle, thrust) + external_torque - omega.cross(inertia.cwiseProduct(omega));
    Eigen::Vector3d a = tau.cwiseQuotient(inertia);
    if (roll_locked) a[0] = 0.0;
    return a;
  }
  void Step(const std::array<double, 4>& command) {
    thrust += (ToVector(command) - thrust) * (1.0 - std::exp(-kDt / motor_tau_s));
    const Eigen::Vector3d k1 = Acceleration(w);
    const Eigen::Vector3d k2 = Acceleration(w + 0.5 * kDt * k1);
    const Eigen::Vector3d k3 = Acceleration(w + 0.5 * kDt * k2);
    const Eigen::Vector3d k4 = Acceleration(w + kDt * k3);
    w += kDt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

// Rate loop used on the ideal plant: alpha = -gain w, tau = J alpha + w x J w (eq. 36).
IndiCommand RateCommand(const VehicleParams& v, const Eigen::Vector3d& w, double gain, double thrust_N, Mode mode) {
  IndiCommand c;
  c.thrust_N = thrust_N;
  c.alpha_B_radps2 = -gain * w;
  const Eigen::Vector3d J = v.inertia_diag_kgm2;
  c.torque_B_Nm = J.cwiseProduct(c.alpha_B_radps2) + w.cross(J.cwiseProduct(w));
  c.mode = mode;
  return c;
}

TEST(Indi, Eq37AtSteadyMeasurements) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  const Eigen::Vector3d w0(0.1, -0.2, 0.05);
  const Eigen::Vector4d t_meas(2.0, 2.4, 2.2, 2.3);
  IndiCommand cmd;
  cmd.thrust_N = 9.0;
  cmd.torque_B_Nm = Eigen::Vector3d(0.01, -0.02, 0.003);
  cmd.alpha_B_radps2 = Eigen::Vector3d(3.0, -2.0, 1.0);
  cmd.mode = Mode::kAerial;
  IndiOutput out;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(indi.set_command(cmd, k * kDt), CommandCheck::kAccepted);
    indi.update(Measure(k * kDt, w0, SpeedsOf(v, t_meas)), &out);
  }
  const Eigen::Vector3d J = v.inertia_diag_kgm2;
  const Eigen::Vector3d tau_m = TorqueOfThrusts(v, t_meas);
  // Steady filters: w_hat = w0, alpha_hat = 0, tau_hat = tau_m.
  EXPECT_LT((out.status.w_hat_B_radps - w0).norm(), 1e-12);
  EXPECT_LT(out.status.alpha_hat_B_radps2.norm(), 1e-9);
  EXPECT_LT((out.status.tau_hat_B_Nm - tau_m).norm(), 1e-12);
  // eq. 34: tau_e = J alpha_hat - tau_hat + w_hat x J w_hat.
  EXPECT_LT((out.status.tau_ext_B_Nm - (-tau_m + w0.cross(J.cwiseProduct(w0)))).norm(), 1e-11);
  // eq. 37: tau_d = tau_hat + J (alpha_des - alpha_hat).
  const Eigen::Vector3d expected = tau_m + J.cwiseProduct(cmd.alpha_B_radps2);
  EXPECT_EQ(out.status.state, IndiState::kIndi) << out.status.message;
  EXPECT_DOUBLE_EQ(out.status.wrench_demand[0], cmd.thrust_N);
  EXPECT_LT((out.status.wrench_demand.tail<3>() - expected).norm(), 1e-11);
  // Unsaturated allocation: the rotor thrusts produce exactly [T, tau_d] (eq. 3).
  ASSERT_FALSE(out.status.allocation.saturated);
  const Eigen::Vector4d t = ToVector(out.rotor_thrust_N);
  EXPECT_NEAR(t.sum(), cmd.thrust_N, 1e-12);
  EXPECT_LT((TorqueOfThrusts(v, t) - expected).norm(), 1e-12);
  EXPECT_STREQ(out.status.message, "");
}

TEST(Indi, AngularAccelerationOfAGyroRamp) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  const Eigen::Vector3d a(2.0, -5.0, 0.5);
  IndiOutput out;
  for (int k = 0; k <= 1000; ++k) {
    indi.update(Measure(k * kDt, a * k * kDt, SpeedsOf(v, Eigen::Vector4d::Constant(2.0))), &out);
  }
  EXPECT_LT((out.status.alpha_hat_B_radps2 - a).norm(), 1e-9);
}

TEST(Indi, ExternalTorqueEstimateOnARigidBody) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  IdealPlant plant(v);
  plant.external_torque = Eigen::Vector3d(0.02, -0.01, 0.005);
  // Rotor thrusts that nearly cancel it, held constant (the body slowly spins up).
  Eigen::Vector4d t = Eigen::Vector4d::Constant(2.2);
  const Eigen::Vector4d per_x(-1, 1, 1, -1), per_y(-1, 1, -1, 1), per_z(-1, -1, 1, 1);
  const double l = v.arm_length_m / std::sqrt(2.0), kappa = v.torque_to_thrust_ratio_m();
  t += per_x * (-0.019 / (4 * l)) + per_y * (0.011 / (4 * l)) + per_z * (-0.0045 / (4 * kappa));
  plant.thrust = t;
  std::array<double, 4> cmd{t[0], t[1], t[2], t[3]};
  IndiOutput out;
  for (int k = 0; k < 1000; ++k) {
    indi.update(Measure(k * kDt, plant.w, SpeedsOf(v, plant.thrust)), &out);
    plant.Step(cmd);
  }
  ASSERT_GT(plant.w.norm(), 0.1);  // the body really rotates: the gyroscopic term matters
  EXPECT_LT((out.status.tau_ext_B_Nm - plant.external_torque).norm(), 2e-5) << out.status.tau_ext_B_Nm.transpose();
}

// Rate loop on the ideal plant with a 0.02 N m roll disturbance: pass-through settles at the
// analytic rate w_x = tau_e / (J_x gain); INDI removes it.
TEST(Indi, RejectsConstantDisturbanceOnIdealPlant) {
  const VehicleParams v;
  const double gain = 20.0;
  for (bool enabled : {true, false}) {
    IndiParams p;
    p.enabled = enabled;
    Indi indi(v, p);
    IdealPlant plant(v);
    plant.external_torque = Eigen::Vector3d(0.02, 0.0, 0.0);
    IndiOutput out;
    for (int k = 0; k < 3000; ++k) {
      const double t = k * kDt;
      // Controller at 200 Hz on the true rate, as the NMPC would run on odometry.
      if (k % 5 == 0) indi.set_command(RateCommand(v, plant.w, gain, v.hover_thrust_N(), Mode::kAerial), t);
      indi.update(Measure(t, plant.w, SpeedsOf(v, plant.thrust)), &out);
      plant.Step(out.rotor_thrust_N);
    }
    if (enabled) {
      EXPECT_EQ(out.status.state, IndiState::kIndi);
      EXPECT_LT(plant.w.norm(), 2e-3) << plant.w.transpose();
      EXPECT_NEAR(out.status.tau_ext_B_Nm[0], 0.02, 1e-4);
    } else {
      EXPECT_EQ(out.status.state, IndiState::kPassThrough);
      EXPECT_NEAR(plant.w[0], 0.02 / (v.inertia_diag_kgm2[0] * gain), 2e-3);
    }
  }
}

TEST(Indi, StableUnderInertiaMismatchOnIdealPlant) {
  const VehicleParams v;
  for (double scale : {0.6, 0.8, 1.2, 1.5}) {
    Indi indi(v, IndiParams());
    IdealPlant plant(v);
    plant.inertia = scale * v.inertia_diag_kgm2;
    plant.w = Eigen::Vector3d(1.0, -1.0, 0.5);
    plant.external_torque = Eigen::Vector3d(0.01, 0.01, -0.005);
    IndiOutput out;
    for (int k = 0; k < 3000; ++k) {
      if (k % 5 == 0) indi.set_command(RateCommand(v, plant.w, 20.0, v.hover_thrust_N(), Mode::kAerial), k * kDt);
      indi.update(Measure(k * kDt, plant.w, SpeedsOf(v, plant.thrust)), &out);
      plant.Step(out.rotor_thrust_N);
    }
    EXPECT_LT(plant.w.norm(), 2e-3) << "inertia scale " << scale;
  }
}

TEST(Indi, PassThroughSendsTheCommandTorque) {
  const VehicleParams v;
  IndiParams p;
  p.enabled = false;
  Indi indi(v, p);
  IndiCommand cmd;
  cmd.thrust_N = 8.0;
  cmd.torque_B_Nm = Eigen::Vector3d(0.05, -0.03, 0.01);
  cmd.alpha_B_radps2 = Eigen::Vector3d(100.0, 100.0, 100.0);  // ignored in pass-through
  cmd.mode = Mode::kAerial;
  IndiOutput out;
  for (int k = 0; k < 50; ++k) {
    indi.set_command(cmd, k * kDt);
    indi.update(Measure(k * kDt, Eigen::Vector3d(0.3, 0.2, 0.1), SpeedsOf(v, Eigen::Vector4d(1, 2, 3, 2))), &out);
    ASSERT_EQ(out.status.state, IndiState::kPassThrough);
    ASSERT_EQ(out.status.wrench_demand, Eigen::Vector4d(8.0, 0.05, -0.03, 0.01));
  }
  const Eigen::Vector4d t = ToVector(out.rotor_thrust_N);
  EXPECT_NEAR(t.sum(), 8.0, 1e-12);
  EXPECT_LT((TorqueOfThrusts(v, t) - cmd.torque_B_Nm).norm(), 1e-12);
}

// The vehicle is held on all axes (gyro stays zero) while the command asks for acceleration: the
// worst case of the ground holding the vehicle. Rotor speeds follow the output (ideal motors).
struct HeldRun {
  Eigen::Vector3d max_compensation = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_compensation = Eigen::Vector3d::Zero();
};
HeldRun RunHeld(Mode mode, int steps) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  IndiCommand cmd;
  cmd.thrust_N = 6.0;
  cmd.alpha_B_radps2 = Eigen::Vector3d(2.0, 2.0, 2.0);
  cmd.torque_B_Nm = v.inertia_diag_kgm2.cwiseProduct(cmd.alpha_B_radps2);
  cmd.mode = mode;
  IndiOutput out;
  out.rotor_thrust_N.fill(1.5);
  HeldRun run;
  for (int k = 0; k < steps; ++k) {
    indi.set_command(cmd, k * kDt);
    indi.update(Measure(k * kDt, Eigen::Vector3d::Zero(), SpeedsOf(v, ToVector(out.rotor_thrust_N))), &out);
    const Eigen::Vector3d c = out.status.wrench_demand.tail<3>() - cmd.torque_B_Nm;
    run.max_compensation = run.max_compensation.cwiseMax(c.cwiseAbs());
    run.last_compensation = c;
  }
  return run;
}

TEST(Indi, TerrestrialPolicyDoesNotFightTheGround) {
  const IndiParams p;
  const HeldRun ground = RunHeld(Mode::kTerrestrial, 2000);
  EXPECT_EQ(ground.max_compensation[0], 0.0);  // roll: the command torque, untouched
  EXPECT_LE(ground.max_compensation[1], p.terrestrial_max_compensation_pitch_Nm + 1e-15);
  EXPECT_LE(ground.max_compensation[2], p.terrestrial_max_compensation_yaw_Nm + 1e-15);
  EXPECT_NEAR(ground.last_compensation[2], p.terrestrial_max_compensation_yaw_Nm, 1e-12);  // bound reached
  // The same held vehicle in aerial mode shows the wind-up that the policy prevents on roll.
  const HeldRun air = RunHeld(Mode::kAerial, 2000);
  EXPECT_NEAR(air.last_compensation[0], p.aerial_max_compensation_roll_Nm, 1e-12);
}

TEST(Indi, TerrestrialModeCompensatesPitchWithRollHeld) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  IdealPlant plant(v);
  plant.roll_locked = true;
  plant.external_torque = Eigen::Vector3d(0.03, 0.02, 0.0);  // roll part taken by the ground
  plant.thrust = Eigen::Vector4d::Constant(1.2);
  IndiOutput out;
  IndiCommand cmd;
  for (int k = 0; k < 3000; ++k) {
    if (k % 5 == 0) {
      cmd = RateCommand(v, plant.w, 20.0, 4.8, Mode::kTerrestrial);
      indi.set_command(cmd, k * kDt);
    }
    indi.update(Measure(k * kDt, plant.w, SpeedsOf(v, plant.thrust)), &out);
    plant.Step(out.rotor_thrust_N);
    // Roll: the command torque, although the estimate sees the ground's 0.03 N m reaction.
    ASSERT_EQ(out.status.wrench_demand[1], cmd.torque_B_Nm[0]) << "step " << k;
  }
  // The roll estimate is the external 0.03 N m plus the ground's -0.03 N m reaction.
  EXPECT_NEAR(out.status.tau_ext_B_Nm[0], 0.0, 1e-3);
  EXPECT_LT(std::abs(plant.w[1]), 2e-3);  // pitch disturbance removed
  EXPECT_NEAR(out.status.tau_ext_B_Nm[1], 0.02, 2e-4);
}

TEST(Indi, CompensationBoundsFollowModeChangesAtTheirRate) {
  const VehicleParams v;
  const IndiParams p;
  Indi indi(v, p);
  IndiCommand cmd;
  cmd.thrust_N = 5.0;
  cmd.mode = Mode::kTerrestrial;
  IndiOutput out;
  const auto rpm = SpeedsOf(v, Eigen::Vector4d::Constant(1.25));
  indi.set_command(cmd, 0.0);
  indi.update(Measure(0.0, Eigen::Vector3d::Zero(), rpm), &out);
  EXPECT_EQ(out.status.compensation_bound_B_Nm,
            Eigen::Vector3d(p.terrestrial_max_compensation_roll_Nm, p.terrestrial_max_compensation_pitch_Nm,
                            p.terrestrial_max_compensation_yaw_Nm));
  cmd.mode = Mode::kAerial;  // lift-off
  for (int k = 1; k <= 100; ++k) {
    indi.set_command(cmd, k * kDt);
    indi.update(Measure(k * kDt, Eigen::Vector3d::Zero(), rpm), &out);
    const double ramp = p.compensation_bound_rate_Nm_per_s * k * kDt;
    ASSERT_NEAR(out.status.compensation_bound_B_Nm[0], std::min(ramp, p.aerial_max_compensation_roll_Nm), 1e-12);
    ASSERT_NEAR(out.status.compensation_bound_B_Nm[2],
                std::min(p.terrestrial_max_compensation_yaw_Nm + ramp, p.aerial_max_compensation_yaw_Nm), 1e-12);
  }
}

TEST(Indi, SafeCommandWithoutAFreshCommand) {
  const VehicleParams v;
  const IndiParams p;
  Indi indi(v, p);
  const auto hover_rpm = SpeedsOf(v, Eigen::Vector4d::Constant(v.hover_thrust_N() / 4));
  IndiOutput out;
  // Never commanded: rotors stop.
  const Eigen::Vector3d spin(1.0, 0.0, 0.0);
  indi.update(Measure(0.0, spin, hover_rpm), &out);
  EXPECT_EQ(out.status.state, IndiState::kSafeCommand);
  EXPECT_STREQ(out.status.message, "no control command yet: safe command");
  for (double t : out.rotor_thrust_N) EXPECT_EQ(t, v.rotor_thrust_min_N);

  // Aerial command at t = 0, then silence: fresh up to the timeout, safe after it.
  IndiCommand cmd;
  cmd.thrust_N = v.hover_thrust_N();
  cmd.mode = Mode::kAerial;
  indi.set_command(cmd, 0.0);
  int k = 1;
  for (; k * kDt < p.stale_command_timeout_s - 0.5 * kDt; ++k) {
    indi.update(Measure(k * kDt, spin, hover_rpm), &out);
    ASSERT_EQ(out.status.state, IndiState::kIndi) << "t = " << k * kDt;
  }
  indi.update(Measure(p.stale_command_timeout_s + kDt, spin, hover_rpm), &out);
  EXPECT_EQ(out.status.state, IndiState::kSafeCommand);
  EXPECT_STREQ(out.status.message, "control command stale: safe command");
  EXPECT_FALSE(out.status.command_fresh);
  EXPECT_NEAR(ToVector(out.rotor_thrust_N).sum(), p.fallback_thrust_ratio * v.hover_thrust_N(), 1e-12);
  // Rate damping: alpha = -10 * 1 rad/s^2 about x; steady measurements so tau_d = J alpha.
  EXPECT_NEAR(out.status.wrench_demand[1], -p.fallback_rate_damping_per_s * v.inertia_diag_kgm2[0], 1e-9);
  EXPECT_GT(out.status.safe_command_updates, 0u);

  // Terrestrial command gone stale: rotors stop.
  cmd.mode = Mode::kTerrestrial;
  indi.set_command(cmd, 1.0);
  indi.update(Measure(1.2, Eigen::Vector3d::Zero(), hover_rpm), &out);
  EXPECT_EQ(out.status.state, IndiState::kSafeCommand);
  for (double t : out.rotor_thrust_N) EXPECT_EQ(t, v.rotor_thrust_min_N);
}

TEST(Indi, RejectsNonFiniteCommandsAndKeepsThePreviousOne) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  Indi twin(v, IndiParams());  // never sees the bad commands
  IndiCommand good;
  good.thrust_N = 8.0;
  good.torque_B_Nm = Eigen::Vector3d(0.01, 0.0, 0.0);
  good.alpha_B_radps2 = Eigen::Vector3d(1.0, 0.0, 0.0);
  good.mode = Mode::kAerial;
  EXPECT_EQ(indi.set_command(good, 0.0), CommandCheck::kAccepted);
  twin.set_command(good, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  IndiCommand bad = good;
  bad.thrust_N = nan;
  EXPECT_EQ(indi.set_command(bad, 0.001), CommandCheck::kRejectedNonFinite);
  bad = good;
  bad.alpha_B_radps2[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(indi.set_command(bad, 0.001), CommandCheck::kRejectedNonFinite);
  bad = good;
  bad.torque_B_Nm[1] = -nan;
  EXPECT_EQ(indi.set_command(bad, 0.001), CommandCheck::kRejectedNonFinite);
  EXPECT_EQ(indi.set_command(good, nan), CommandCheck::kRejectedTime);
  IndiOutput a, b;
  const auto rpm = SpeedsOf(v, Eigen::Vector4d::Constant(2.0));
  indi.update(Measure(0.002, Eigen::Vector3d::Zero(), rpm), &a);
  twin.update(Measure(0.002, Eigen::Vector3d::Zero(), rpm), &b);
  EXPECT_EQ(a.rotor_thrust_N, b.rotor_thrust_N);
  EXPECT_EQ(a.status.commands_rejected, 4u);
  EXPECT_EQ(a.status.state, IndiState::kIndi);
}

TEST(Indi, BadSensorSamplesAreHeldAndStaleSensorsFallBackToPassThrough) {
  const VehicleParams v;
  const IndiParams p;
  Indi indi(v, p);
  Indi twin(v, p);  // gets the last good sample instead of the bad ones
  IndiCommand cmd;
  cmd.thrust_N = 8.0;
  cmd.torque_B_Nm = Eigen::Vector3d(0.02, -0.01, 0.004);
  cmd.alpha_B_radps2 = Eigen::Vector3d(1.0, -1.0, 0.5);
  cmd.mode = Mode::kAerial;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d w_good(0.2, 0.1, -0.1);
  const auto rpm_good = SpeedsOf(v, Eigen::Vector4d(1.8, 2.1, 2.0, 2.2));
  IndiOutput a, b;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kDt;
    indi.set_command(cmd, t);
    twin.set_command(cmd, t);
    IndiMeasurement m = Measure(t, w_good * std::sin(10 * t), rpm_good);
    IndiMeasurement held = m;
    if (k >= 100 && k < 105) {  // five bad gyro samples, then five bad rotor-speed samples
      m.gyro_B_radps[k % 3] = (k % 2 == 0) ? nan : 1e3;
      held.gyro_B_radps = w_good * std::sin(10 * 99 * kDt);
    } else if (k >= 105 && k < 110) {
      m.rotor_speed_rpm[1] = (k % 2 == 0) ? std::numeric_limits<double>::infinity() : 1e6;
      held.rotor_speed_rpm = rpm_good;  // same as the last good one
    }
    indi.update(m, &a);
    twin.update(held, &b);
    ASSERT_EQ(a.rotor_thrust_N, b.rotor_thrust_N) << "step " << k;
    ASSERT_EQ(a.status.state, IndiState::kIndi) << "step " << k;  // short gaps: INDI stays on
    if (k >= 100 && k < 105) {
      ASSERT_FALSE(a.status.gyro_accepted);
      ASSERT_STREQ(a.status.message, "gyro sample rejected (non-finite or implausible): previous sample held");
    }
    if (k >= 105 && k < 110) {
      ASSERT_FALSE(a.status.rotor_speed_accepted);
    }
  }
  EXPECT_EQ(a.status.gyro_rejected, 5u);
  EXPECT_EQ(a.status.rotor_speed_rejected, 5u);

  // Rotor speeds stop arriving: after sensor_timeout_s the command torque is passed through.
  const double t_last_rpm = 0.199;
  int k = 200;
  for (; k < 260; ++k) {
    const double t = k * kDt;
    indi.set_command(cmd, t);
    IndiMeasurement m = Measure(t, w_good, rpm_good);
    m.rotor_speed_stamp_s = t_last_rpm;
    indi.update(m, &a);
    if (std::abs(t - t_last_rpm - p.sensor_timeout_s) < 0.5 * kDt) continue;  // boundary step
    if (t - t_last_rpm > p.sensor_timeout_s) {
      ASSERT_EQ(a.status.state, IndiState::kSensorFallback) << "t = " << t;
      ASSERT_EQ(a.status.wrench_demand.tail<3>(), cmd.torque_B_Nm);
      ASSERT_STREQ(a.status.message, "rotor speeds missing or stale: INDI off, command torque passed through");
    } else {
      ASSERT_EQ(a.status.state, IndiState::kIndi) << "t = " << t;
    }
  }
  // They return: INDI is back at once (the torque filter restarts from the fresh sample).
  indi.set_command(cmd, k * kDt);
  indi.update(Measure(k * kDt, w_good, rpm_good), &a);
  EXPECT_EQ(a.status.state, IndiState::kIndi);
  EXPECT_LT((a.status.tau_hat_B_Nm - TorqueOfThrusts(v, Eigen::Vector4d(1.8, 2.1, 2.0, 2.2))).norm(), 1e-12);

  // The gyro goes bad for longer than the timeout.
  for (int j = 1; j <= 40; ++j) {
    const double t = (k + j) * kDt;
    indi.set_command(cmd, t);
    IndiMeasurement m = Measure(t, Eigen::Vector3d(nan, 0, 0), rpm_good);
    indi.update(m, &a);
    if (std::abs(j * kDt - p.sensor_timeout_s) < 0.5 * kDt) continue;  // boundary step
    ASSERT_EQ(a.status.state, j * kDt > p.sensor_timeout_s ? IndiState::kSensorFallback : IndiState::kIndi)
        << "j = " << j;
  }
  EXPECT_STREQ(a.status.message, "gyro missing or stale: INDI off, command torque passed through");
}

TEST(Indi, OutputsStayFiniteAndWithinLimitsUnderGarbage) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), 1e300, -1e300};
  auto value = [&](double scale) {
    const int p = pick(rng);
    return p == 0 ? specials[static_cast<std::size_t>(pick(rng) % 5)] : scale * u(rng);
  };
  IndiOutput out;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * kDt;
    if (pick(rng) < 3) {
      IndiCommand c;
      c.thrust_N = value(40.0);
      c.torque_B_Nm = Eigen::Vector3d(value(2.0), value(2.0), value(1.0));
      c.alpha_B_radps2 = Eigen::Vector3d(value(500.0), value(500.0), value(200.0));
      c.mode = pick(rng) < 5 ? Mode::kAerial : Mode::kTerrestrial;
      indi.set_command(c, pick(rng) == 0 ? value(1.0) : t);
    }
    IndiMeasurement m;
    m.t_s = pick(rng) == 0 ? value(1.0) : t;
    m.gyro_B_radps = Eigen::Vector3d(value(20.0), value(20.0), value(20.0));
    for (double& r : m.rotor_speed_rpm) r = std::abs(value(25000.0));
    m.rotor_speed_stamp_s = pick(rng) == 0 ? value(1.0) : t;
    indi.update(m, &out);
    for (double thrust : out.rotor_thrust_N) {
      ASSERT_TRUE(std::isfinite(thrust)) << "step " << k;
      ASSERT_GE(thrust, v.rotor_thrust_min_N) << "step " << k;
      ASSERT_LE(thrust, v.rotor_thrust_max_N) << "step " << k;
    }
  }
}

TEST(Indi, SetCommandAndUpdateDoNotAllocate) {
  const VehicleParams v;
  Indi indi(v, IndiParams());
  IndiCommand cmd;
  cmd.thrust_N = 8.0;
  cmd.mode = Mode::kAerial;
  IndiOutput out;
  const auto rpm = SpeedsOf(v, Eigen::Vector4d::Constant(2.0));
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 1000; ++k) {
    if (k % 5 == 0) indi.set_command(cmd, k * kDt);
    indi.update(Measure(k * kDt, Eigen::Vector3d(0.1, 0.2, 0.3) * std::sin(k * 0.01), rpm), &out);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace tabv::indi
