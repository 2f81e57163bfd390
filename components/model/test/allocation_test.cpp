#include "tabv/model/allocation.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "tabv/model/dynamics.hpp"

namespace tabv::model {
namespace {

TEST(Allocation, MatrixIsPaperEquation3) {
  const VehicleParams p;
  const Allocation alloc(p);
  const double l = 0.23 / std::sqrt(2.0);
  const double k = 3.7e-10 / 1.7e-8;
  Eigen::Matrix4d expected;
  expected << 1, 1, 1, 1,  //
      -l, l, l, -l,        //
      -l, l, -l, l,        //
      -k, -k, k, k;
  EXPECT_LT((alloc.M() - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((alloc.M() * alloc.M_inverse() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Allocation, TorqueColumnsAreRotorLeverArms) {
  // Independent of eq. 3: torque of thrust t along z_B at r is r x (0, 0, t).
  const VehicleParams p;
  const Allocation alloc(p);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d tau = p.rotor_position_B(i).cross(Eigen::Vector3d(0, 0, 1.0));
    EXPECT_NEAR(alloc.M()(1, i), tau.x(), 1e-15);
    EXPECT_NEAR(alloc.M()(2, i), tau.y(), 1e-15);
  }
}

TEST(Allocation, HoverGivesZeroAcceleration) {
  const VehicleParams p;
  const Allocation alloc(p);
  const Eigen::Vector4d hover(p.hover_thrust_N(), 0, 0, 0);
  AllocationResult r;
  const Eigen::Vector4d t = alloc.thrusts_from_wrench(hover, &r);
  EXPECT_FALSE(r.saturated);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(t[i], 0.91 * 9.81 / 4.0, 1e-12);
  const UnifiedDynamics dyn(p);
  const State x = UnifiedDynamics::make_state(Eigen::Vector3d(1, 2, 3), Eigen::Vector4d(1, 0, 0, 0),
                                              Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const State xdot = dyn.derivative(x, alloc.wrench_from_thrusts(t), Mode::kAerial);
  EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Allocation, RoundTripBothWays) {
  const VehicleParams p;
  const Allocation alloc(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> thrust(0.2, 4.5);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector4d t(thrust(rng), thrust(rng), thrust(rng), thrust(rng));
    const Eigen::Vector4d u = alloc.wrench_from_thrusts(t);
    AllocationResult r;
    const Eigen::Vector4d back = alloc.thrusts_from_wrench(u, &r);
    EXPECT_FALSE(r.saturated);
    EXPECT_LT((back - t).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((r.achieved_wrench - u).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Allocation, YawGivesWayFirst) {
  const VehicleParams p;
  const Allocation alloc(p);
  // Hover thrust with some roll torque and a large yaw demand that does not fit.
  const Eigen::Vector4d u(p.hover_thrust_N(), 0.1, -0.05, 0.2);
  AllocationResult r;
  const Eigen::Vector4d t = alloc.thrusts_from_wrench(u, &r);
  EXPECT_TRUE(r.saturated);
  EXPECT_LT(r.yaw_scale, 1.0);
  EXPECT_GT(r.yaw_scale, 0.0);
  EXPECT_FALSE(r.thrust_shifted);
  EXPECT_EQ(r.roll_pitch_scale, 1.0);
  EXPECT_NEAR(r.achieved_wrench[0], u[0], 1e-12);
  EXPECT_NEAR(r.achieved_wrench[1], u[1], 1e-12);
  EXPECT_NEAR(r.achieved_wrench[2], u[2], 1e-12);
  EXPECT_NEAR(r.achieved_wrench[3], r.yaw_scale * u[3], 1e-12);
  // The largest yaw that fits: some rotor is on a limit.
  const bool on_limit = (t.array() - p.rotor_thrust_max_N).abs().minCoeff() < 1e-9 ||
                        (t.array() - p.rotor_thrust_min_N).abs().minCoeff() < 1e-9;
  EXPECT_TRUE(on_limit);
}

TEST(Allocation, ThrustShiftsToKeepRollPitch) {
  const VehicleParams p;
  const Allocation alloc(p);
  // Near full thrust with a roll torque: rotors on one side would exceed the maximum.
  const Eigen::Vector4d u(4.0 * p.rotor_thrust_max_N - 0.1, 0.3, 0.0, 0.0);
  AllocationResult r;
  const Eigen::Vector4d t = alloc.thrusts_from_wrench(u, &r);
  EXPECT_TRUE(r.thrust_shifted);
  EXPECT_EQ(r.roll_pitch_scale, 1.0);
  EXPECT_NEAR(r.achieved_wrench[1], 0.3, 1e-12);
  EXPECT_NEAR(r.achieved_wrench[2], 0.0, 1e-12);
  EXPECT_LT(r.achieved_wrench[0], u[0]);
  EXPECT_NEAR(t.maxCoeff(), p.rotor_thrust_max_N, 1e-12);
}

TEST(Allocation, RollPitchScaledWhenSpreadExceedsRange) {
  const VehicleParams p;
  const Allocation alloc(p);
  const Eigen::Vector4d u(p.hover_thrust_N(), 3.0, 2.0, 0.1);
  AllocationResult r;
  const Eigen::Vector4d t = alloc.thrusts_from_wrench(u, &r);
  EXPECT_LT(r.roll_pitch_scale, 1.0);
  EXPECT_EQ(r.yaw_scale, 0.0);  // no room left for yaw
  // Direction of the roll/pitch torque is kept.
  EXPECT_NEAR(r.achieved_wrench[1] / r.achieved_wrench[2], 1.5, 1e-9);
  EXPECT_GE(t.minCoeff(), p.rotor_thrust_min_N);
  EXPECT_LE(t.maxCoeff(), p.rotor_thrust_max_N);
  EXPECT_NEAR(t.maxCoeff() - t.minCoeff(), p.rotor_thrust_max_N - p.rotor_thrust_min_N, 1e-12);
}

TEST(Allocation, RandomDemandsStayWithinLimits) {
  const VehicleParams p;
  const Allocation alloc(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> T(-5.0, 30.0), tau(-1.0, 1.0), tz(-0.3, 0.3);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector4d u(T(rng), tau(rng), tau(rng), tz(rng));
    AllocationResult r;
    const Eigen::Vector4d t = alloc.thrusts_from_wrench(u, &r);
    EXPECT_GE(t.minCoeff(), p.rotor_thrust_min_N);
    EXPECT_LE(t.maxCoeff(), p.rotor_thrust_max_N);
    const Eigen::Vector4d raw = alloc.thrusts_from_wrench_unlimited(u);
    const bool inside = raw.minCoeff() >= p.rotor_thrust_min_N && raw.maxCoeff() <= p.rotor_thrust_max_N;
    EXPECT_EQ(r.saturated, !inside);
    // Yaw never grows and never changes sign.
    EXPECT_LE(std::abs(r.achieved_wrench[3]), std::abs(u[3]) + 1e-12);
    EXPECT_GE(r.achieved_wrench[3] * u[3], -1e-15);
  }
}

}  // namespace
}  // namespace tabv::model
