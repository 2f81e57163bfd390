#include "tabv/model/dynamics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace tabv::model {
namespace {

using test::AttitudeError;
using test::QuatFromZyx;
using test::RandomUnitQuaternion;
using test::RotationOf;

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

TEST(Dynamics, FreeFallAndConstantThrustAreExactParabolas) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  // Tilted, non-rotating: a = T/m z_B - g e3 is constant, so p(t) is a parabola; RK4 is exact for it.
  const Eigen::Vector4d q = QuatFromZyx(0.3, 0.2, -0.1);
  const Eigen::Vector3d p0(1, -2, 3), v0(0.5, 0.2, -0.3);
  State x = UnifiedDynamics::make_state(p0, q, v0, kZero);
  const Input u(6.0, 0, 0, 0);
  const Eigen::Vector3d a = 6.0 / 0.91 * RotationOf(q).col(2) - 9.81 * Eigen::Vector3d::UnitZ();
  for (int k = 0; k < 50; ++k) x = dyn.rk4_step(x, u, 0.02, Mode::kAerial);
  const double t = 1.0;
  EXPECT_LT((x.segment<3>(kPos) - (p0 + v0 * t + 0.5 * a * t * t)).norm(), 1e-12);
  EXPECT_LT((x.segment<3>(kVel) - (v0 + a * t)).norm(), 1e-12);
  EXPECT_LT(AttitudeError(x.segment<4>(kQuat), q), 1e-12);
  // Free fall.
  const State f = dyn.derivative(x, Input::Zero(), Mode::kAerial);
  EXPECT_LT((f.segment<3>(kVel) - Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-14);
}

TEST(Dynamics, SpinAboutPrincipalAxisMatchesClosedForm) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  const double r = 2.0;  // torque-free spin about z_B: q(t) = [cos(r t / 2), 0, 0, sin(r t / 2)]
  State x = UnifiedDynamics::make_state(kZero, Eigen::Vector4d(1, 0, 0, 0), kZero, Eigen::Vector3d(0, 0, r));
  const Input u(vp.hover_thrust_N(), 0, 0, 0);
  for (int k = 0; k < 100; ++k) x = dyn.rk4_step(x, u, 0.01, Mode::kAerial);
  const Eigen::Vector4d expected(std::cos(r * 0.5), 0, 0, std::sin(r * 0.5));
  EXPECT_LT((x.segment<4>(kQuat) - expected).norm(), 1e-9);
  // Inside an RK4 step the stage quaternions are not unit and the thrust direction scales with |q|^2;
  // that is RK4's own truncation error here (1e-9 m after 1 s), not a model error.
  EXPECT_LT(x.segment<3>(kPos).norm(), 1e-8);
}

TEST(Dynamics, EulerEquationWithGyroscopicTerm) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  const Eigen::Vector3d w(1.0, -2.0, 0.5), tau(0.01, -0.02, 0.003);
  const double Ix = 7.7e-3, Iy = 3.4e-3, Iz = 7.3e-3;
  // Euler's equations written out component by component.
  const Eigen::Vector3d expected((tau.x() - (Iz - Iy) * w.y() * w.z()) / Ix, (tau.y() - (Ix - Iz) * w.z() * w.x()) / Iy,
                                 (tau.z() - (Iy - Ix) * w.x() * w.y()) / Iz);
  const State x = UnifiedDynamics::make_state(kZero, QuatFromZyx(0.1, 0.2, 0.3), kZero, w);
  const State f = dyn.derivative(x, Input(5.0, tau.x(), tau.y(), tau.z()), Mode::kAerial);
  EXPECT_LT((f.segment<3>(kOmega) - expected).norm(), 1e-12);
  // q_dot = 1/2 q o [0, w] against Eigen's quaternion product.
  const Eigen::Vector4d q = x.segment<4>(kQuat);
  const Eigen::Quaterniond qd = Eigen::Quaterniond(q[0], q[1], q[2], q[3]) * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
  EXPECT_LT((f.segment<4>(kQuat) - 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z())).norm(), 1e-14);
}

TEST(Dynamics, TerrestrialForcesMatchClosedForm) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  const double m = vp.mass_kg, g = vp.gravity_mps2;
  // Driving along heading psi at speed v, pitched forward by theta, turning at psi_dot (no roll):
  // w_B = [-sin(theta) psi_dot, theta_dot, cos(theta) psi_dot].
  const double psi = 0.7, theta = 0.25, v = 1.5, psi_dot = 0.4, T = 4.0;
  const Eigen::Vector3d x_C(std::cos(psi), std::sin(psi), 0), y_C(-std::sin(psi), std::cos(psi), 0);
  const Eigen::Vector3d w_B(-std::sin(theta) * psi_dot, 0.0, std::cos(theta) * psi_dot);
  const State x = UnifiedDynamics::make_state(Eigen::Vector3d(2, 3, vp.contact_height_m()), QuatFromZyx(psi, theta, 0),
                                              v * x_C, w_B);
  const Input u(T, 0, 0, 0);
  const ContactForces c = dyn.contact_forces(x, u);
  EXPECT_NEAR(c.normal_force_N, m * g - T * std::cos(theta), 1e-12);
  EXPECT_NEAR(c.lateral_force_N, m * v * psi_dot, 1e-12);  // centripetal force of the turn
  EXPECT_NEAR(dyn.normal_force_N(x, u), c.normal_force_N, 0.0);
  const State f = dyn.derivative(x, u, Mode::kTerrestrial);
  const Eigen::Vector3d a = f.segment<3>(kVel);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  EXPECT_NEAR(a.dot(x_C), T * std::sin(theta) / m, 1e-12);  // eq. 9
  EXPECT_NEAR(a.dot(y_C), v * psi_dot, 1e-12);
  // Aerial mode ignores the ground: falls with the vertical thrust deficit.
  const State fa = dyn.derivative(x, u, Mode::kAerial);
  EXPECT_NEAR(fa[kVel + 2], T * std::cos(theta) / m - g, 1e-12);
}

TEST(Dynamics, LiftOffMakesNormalForceNegative) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  const State x = UnifiedDynamics::make_state(Eigen::Vector3d(0, 0, vp.contact_height_m()), Eigen::Vector4d(1, 0, 0, 0),
                                              kZero, kZero);
  EXPECT_GT(dyn.normal_force_N(x, Input(0.5 * vp.hover_thrust_N(), 0, 0, 0)), 0.0);
  EXPECT_NEAR(dyn.normal_force_N(x, Input(vp.hover_thrust_N(), 0, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(dyn.normal_force_N(x, Input(12.0, 0, 0, 0)), vp.hover_thrust_N() - 12.0, 1e-12);
}

// Constraint values: p_z - h_c, lateral body velocity, e3 . y_B (= cos(pitch) sin(roll)).
Eigen::Vector3d Constraints(const State& x, double h_c) {
  const Eigen::Matrix3d R = RotationOf(x.segment<4>(kQuat));
  return Eigen::Vector3d(x[kPos + 2] - h_c, x.segment<3>(kVel).dot(R.col(1)), R(2, 1));
}

TEST(Dynamics, TerrestrialConstraintsHoldUnderArbitraryInputs) {
  VehicleParams vp;
  for (double k : {0.0, 10.0}) {
    DynamicsParams opt;
    opt.constraint_stabilization_rate_radps = k;
    const UnifiedDynamics dyn(vp, opt);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    // Start on the manifold: no roll, no lateral velocity, roll rate zero.
    const double theta = 0.2;
    State x = UnifiedDynamics::make_state(Eigen::Vector3d(0, 0, vp.contact_height_m()), QuatFromZyx(1.0, theta, 0),
                                          1.2 * Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0),
                                          Eigen::Vector3d(-std::sin(theta) * 0.3, 0.1, std::cos(theta) * 0.3));
    for (int n = 0; n < 1000; ++n) {
      const Input u(4.0 + U(rng), 0.002 * U(rng), 0.002 * U(rng), 0.002 * U(rng));
      x = dyn.rk4_step(x, u, 0.001, Mode::kTerrestrial);
    }
    const Eigen::Vector3d c = Constraints(x, vp.contact_height_m());
    EXPECT_LT(c.cwiseAbs().maxCoeff(), 1e-9) << "k = " << k << ": " << c.transpose();
    EXPECT_GT(x.segment<3>(kVel).norm(), 0.1);  // it did move
  }
}

TEST(Dynamics, ConstraintStabilizationPullsBackToTheGround) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);  // default rate 10 rad/s
  State x =
      UnifiedDynamics::make_state(Eigen::Vector3d(0, 0, vp.contact_height_m() + 0.02), QuatFromZyx(0.3, 0.1, 0.05),
                                  Eigen::Vector3d(1.0, 0.3, 0.05), Eigen::Vector3d(0.2, 0.0, 0.1));
  const Eigen::Vector3d c0 = Constraints(x, vp.contact_height_m());
  EXPECT_GT(c0.cwiseAbs().minCoeff(), 1e-3);
  for (int n = 0; n < 200; ++n) x = dyn.rk4_step(x, Input(4.0, 0, 0, 0), 0.01, Mode::kTerrestrial);
  const Eigen::Vector3d c = Constraints(x, vp.contact_height_m());
  EXPECT_LT(c.cwiseAbs().maxCoeff(), 1e-5) << c.transpose();
}

// Random states for the Jacobian checks. kOnGround: on the terrestrial manifold; kNearGround: off it
// by realistic amounts (roll, lateral and vertical velocity, height); kAnywhere: any attitude (aerial).
enum class Kind { kOnGround, kNearGround, kAnywhere };
State RandomState(std::mt19937* rng, Kind kind, double h_c) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  if (kind == Kind::kAnywhere) {
    return UnifiedDynamics::make_state(Eigen::Vector3d(U(*rng), U(*rng), U(*rng)), RandomUnitQuaternion(rng),
                                       2.0 * Eigen::Vector3d(U(*rng), U(*rng), U(*rng)),
                                       2.0 * Eigen::Vector3d(U(*rng), U(*rng), U(*rng)));
  }
  const double psi = 3.0 * U(*rng), theta = 0.4 * U(*rng), psi_dot = U(*rng), v = 2.0 * U(*rng);
  State x =
      UnifiedDynamics::make_state(Eigen::Vector3d(U(*rng), U(*rng), h_c), QuatFromZyx(psi, theta, 0),
                                  v * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0),
                                  Eigen::Vector3d(-std::sin(theta) * psi_dot, U(*rng), std::cos(theta) * psi_dot));
  if (kind == Kind::kNearGround) {
    x.segment<4>(kQuat) = QuatFromZyx(psi, theta, 0.3 * U(*rng));
    x[kPos + 2] += 0.05 * U(*rng);
    x.segment<3>(kVel) += 0.3 * Eigen::Vector3d(U(*rng), U(*rng), U(*rng));
    x.segment<3>(kOmega) += 0.5 * Eigen::Vector3d(U(*rng), U(*rng), U(*rng));
  }
  return x;
}

Kind KindFor(Mode mode, int n) {
  if (n % 2 == 0) return Kind::kOnGround;
  return mode == Mode::kTerrestrial ? Kind::kNearGround : Kind::kAnywhere;
}

Input RandomInput(std::mt19937* rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  return Input(6.0 + 4.0 * U(*rng), 0.05 * U(*rng), 0.05 * U(*rng), 0.01 * U(*rng));
}

TEST(Dynamics, ContinuousJacobiansMatchFiniteDifferences) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  std::mt19937 rng(5);
  for (Mode mode : {Mode::kAerial, Mode::kTerrestrial}) {
    for (int n = 0; n < 40; ++n) {
      const State x = RandomState(&rng, KindFor(mode, n), vp.contact_height_m());
      const Input u = RandomInput(&rng);
      StateJacobian A;
      InputJacobian B;
      const State f = dyn.derivative(x, u, mode, &A, &B);
      EXPECT_LT((f - dyn.derivative(x, u, mode)).norm(), 1e-15);
      const StateJacobian A_fd =
          test::NumericJacobian<kNx, kNx>([&](const State& xx) { return State(dyn.derivative(xx, u, mode)); }, x);
      const InputJacobian B_fd =
          test::NumericJacobian<kNx, kNu>([&](const Input& uu) { return State(dyn.derivative(x, uu, mode)); }, u);
      EXPECT_LT(test::RelativeError(A, A_fd), 1e-6) << ToString(mode) << " sample " << n;
      EXPECT_LT(test::RelativeError(B, B_fd), 1e-6) << ToString(mode) << " sample " << n;
    }
  }
}

TEST(Dynamics, Rk4JacobiansMatchFiniteDifferences) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  std::mt19937 rng(9);
  for (Mode mode : {Mode::kAerial, Mode::kTerrestrial}) {
    for (double dt : {0.01, 0.07}) {
      for (int n = 0; n < 20; ++n) {
        const State x = RandomState(&rng, KindFor(mode, n), vp.contact_height_m());
        const Input u = RandomInput(&rng);
        StateJacobian A;
        InputJacobian B;
        const State next = dyn.rk4_step(x, u, dt, mode, &A, &B);
        EXPECT_LT((next - dyn.rk4_step(x, u, dt, mode)).norm(), 1e-14);
        EXPECT_NEAR(next.segment<4>(kQuat).norm(), 1.0, 1e-15);
        const StateJacobian A_fd =
            test::NumericJacobian<kNx, kNx>([&](const State& xx) { return dyn.rk4_step(xx, u, dt, mode); }, x);
        const InputJacobian B_fd =
            test::NumericJacobian<kNx, kNu>([&](const Input& uu) { return dyn.rk4_step(x, uu, dt, mode); }, u);
        EXPECT_LT(test::RelativeError(A, A_fd), 1e-6) << ToString(mode) << " dt " << dt << " sample " << n;
        EXPECT_LT(test::RelativeError(B, B_fd), 1e-6) << ToString(mode) << " dt " << dt << " sample " << n;
      }
    }
  }
}

TEST(Dynamics, Rk4ConvergesAtFourthOrder) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  std::mt19937 rng(2);
  const State x0 = RandomState(&rng, Kind::kAnywhere, 0.0);
  const Input u(7.0, 0.02, -0.01, 0.005);
  auto run = [&](int steps) {
    State x = x0;
    for (int k = 0; k < steps; ++k) x = dyn.rk4_step(x, u, 1.0 / steps, Mode::kAerial);
    return x;
  };
  const State ref = run(4000);
  const double e1 = (run(50) - ref).norm(), e2 = (run(100) - ref).norm();
  EXPECT_GT(e1 / e2, 12.0);  // 2^4 = 16 for a fourth-order method
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Dynamics, InvalidParamsThrowNamingTheField) {
  VehicleParams vp;
  vp.mass_kg = 0.0;
  try {
    UnifiedDynamics dyn(vp);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos);
  }
  DynamicsParams opt;
  opt.constraint_stabilization_rate_radps = -1.0;
  EXPECT_THROW(UnifiedDynamics(VehicleParams(), opt), std::invalid_argument);
}

}  // namespace
}  // namespace tabv::model
