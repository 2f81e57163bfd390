#include "tabv/model/flatness.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "tabv/model/dynamics.hpp"
#include "test_util.hpp"

namespace tabv::model {
namespace {

using test::AttitudeError;
using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// A quintic p(t) = sum c_k t^k evaluated independently of the library's trajectory code.
struct Quintic {
  std::array<Vec3, 6> c;
  Vec3 d(int order, double t) const {
    Vec3 out = Vec3::Zero();
    for (int k = order; k < 6; ++k) {
      double f = 1.0;
      for (int i = 0; i < order; ++i) f *= k - i;
      out += f * std::pow(t, k - order) * c[static_cast<std::size_t>(k)];
    }
    return out;
  }
};

FlatOutput FlatAt(const Quintic& p, double t, Mode mode, int eta) {
  FlatOutput f;
  f.p_W = p.d(0, t);
  f.v_W = p.d(1, t);
  f.a_W = p.d(2, t);
  f.j_W = p.d(3, t);
  f.s_W = p.d(4, t);
  f.mode = mode;
  f.direction = eta;
  return f;
}

// Random trajectory with horizontal speed well above zero (so the heading is defined) and moderate
// accelerations. Terrestrial: z = contact height.
Quintic RandomQuintic(std::mt19937* rng, bool terrestrial, double h_c) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Quintic q;
  const double heading = 3.14 * U(*rng);
  const double speed = 1.5 + 0.5 * U(*rng);
  q.c[0] = Vec3(U(*rng), U(*rng), terrestrial ? h_c : 1.0 + 0.5 * U(*rng));
  q.c[1] = Vec3(speed * std::cos(heading), speed * std::sin(heading), terrestrial ? 0.0 : 0.5 * U(*rng));
  const double scale[6] = {0, 0, 0.6, 0.4, 0.3, 0.2};
  for (int k = 2; k < 6; ++k) {
    q.c[static_cast<std::size_t>(k)] = scale[k] * Vec3(U(*rng), U(*rng), terrestrial ? 0.0 : U(*rng));
  }
  return q;
}

// Attitude of the flat output computed here from the closed forms, independent of the library:
// aerial z_B = (a + g e3)/|.|, y_B = z_B x x_C/|.|; terrestrial R = Rz(psi) Ry(asin(m a_l / T)).
Eigen::Matrix3d ReferenceAttitude(const FlatOutput& f, const VehicleParams& vp, double psi) {
  const Vec3 x_C(std::cos(psi), std::sin(psi), 0.0);
  if (f.mode == Mode::kAerial) {
    const Vec3 z_B = (f.a_W + vp.gravity_mps2 * Vec3::UnitZ()).normalized();
    const Vec3 y_B = z_B.cross(x_C).normalized();
    Eigen::Matrix3d R;
    R << y_B.cross(z_B), y_B, z_B;
    return R;
  }
  const double theta = std::asin(vp.mass_kg * f.a_W.dot(x_C) / f.thrust_N);
  return (Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY())).toRotationMatrix();
}

double Eq8Heading(const Vec3& v, int eta) { return std::atan2(eta * v.y(), eta * v.x()); }

Eigen::Vector4d QuatOf(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

// Integrates the unified model open loop from the flatness-derived initial state with the
// flatness-derived inputs u(t) (RK4 with u evaluated at the stage times), and returns the largest
// position and attitude errors against the polynomial and the independent reference attitude.
void RoundTrip(const FlatnessMap& flat, const UnifiedDynamics& dyn, const std::function<FlatOutput(double)>& fo,
               double duration_s, double* max_pos_err, double* max_att_err) {
  const double dt = 1e-3;
  const int steps = static_cast<int>(std::lround(duration_s / dt));
  State x = flat.evaluate(fo(0.0)).x;
  *max_pos_err = 0.0;
  *max_att_err = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const FlatOutput f0 = fo(t), fm = fo(t + 0.5 * dt), f1 = fo(t + dt);
    const Mode mode = fm.mode;
    const FlatState s0 = flat.evaluate(f0);
    EXPECT_TRUE(s0.status.ok()) << "t = " << t << ": " << s0.status.ToString();
    if (!s0.status.ok()) return;
    const Input u0 = s0.u, um = flat.evaluate(fm).u, u1 = flat.evaluate(f1).u;
    const State k1 = dyn.derivative(x, u0, mode);
    const State k2 = dyn.derivative(x + 0.5 * dt * k1, um, mode);
    const State k3 = dyn.derivative(x + 0.5 * dt * k2, um, mode);
    const State k4 = dyn.derivative(x + dt * k3, u1, mode);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.segment<4>(kQuat).normalize();
    Vec3 p_ref = f1.p_W;
    const double psi = f1.heading == HeadingSource::kGiven ? f1.psi_rad : Eq8Heading(f1.v_W, f1.direction);
    if (f1.mode == Mode::kTerrestrial) p_ref.z() = dyn.vehicle().contact_height_m();
    *max_pos_err = std::max(*max_pos_err, (x.segment<3>(kPos) - p_ref).norm());
    const Eigen::Vector4d q_ref = QuatOf(ReferenceAttitude(f1, dyn.vehicle(), psi));
    *max_att_err = std::max(*max_att_err, AttitudeError(x.segment<4>(kQuat), q_ref));
  }
}

class FlatnessTest : public ::testing::Test {
 protected:
  VehicleParams vp_;
  FlatnessMap flat_{vp_};
  UnifiedDynamics dyn_{vp_};
};

TEST_F(FlatnessTest, AerialRoundTripAlongVelocity) {
  std::mt19937 rng(21);
  for (int n = 0; n < 6; ++n) {
    const Quintic q = RandomQuintic(&rng, false, 0.0);
    const int eta = n % 2 == 0 ? 1 : -1;
    double pos = 0.0, att = 0.0;
    RoundTrip(
        flat_, dyn_, [&](double t) { return FlatAt(q, t, Mode::kAerial, eta); }, 1.0, &pos, &att);
    EXPECT_LT(pos, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-7) << "sample " << n;  // what RK4 at 1 ms actually achieves
    EXPECT_LT(pos, 1e-9) << "sample " << n;
  }
}

TEST_F(FlatnessTest, AerialRoundTripGivenYaw) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n = 0; n < 4; ++n) {
    const Quintic q = RandomQuintic(&rng, false, 0.0);
    const double y0 = 3.0 * U(rng), y1 = U(rng), y2 = U(rng);
    auto fo = [&](double t) {
      FlatOutput f = FlatAt(q, t, Mode::kAerial, 1);
      f.heading = HeadingSource::kGiven;
      f.psi_rad = y0 + y1 * t + y2 * t * t;
      f.psi_dot_radps = y1 + 2.0 * y2 * t;
      f.psi_ddot_radps2 = 2.0 * y2;
      return f;
    };
    double pos = 0.0, att = 0.0;
    RoundTrip(flat_, dyn_, fo, 1.0, &pos, &att);
    EXPECT_LT(pos, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-7) << "sample " << n;  // what RK4 at 1 ms actually achieves
  }
}

TEST_F(FlatnessTest, TerrestrialRoundTripForwardAndBackward) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int tested = 0;
  for (int n = 0; tested < 6 && n < 100; ++n) {
    const Quintic q = RandomQuintic(&rng, true, vp_.contact_height_m());
    const int eta = n % 2 == 0 ? 1 : -1;
    // A time-varying thrust schedule exercises T_dot and T_ddot in the pitch derivatives.
    const double T0 = 4.5 + U(rng), T1 = 0.5 * U(rng), T2 = 0.5 * U(rng);
    auto fo = [&](double t) {
      FlatOutput f = FlatAt(q, t, Mode::kTerrestrial, eta);
      f.thrust_N = T0 + T1 * t + T2 * t * t;
      f.thrust_dot_Nps = T1 + 2.0 * T2 * t;
      f.thrust_ddot_Nps2 = 2.0 * T2;
      return f;
    };
    // Keep the samples whose longitudinal acceleration the thrust can produce (eq. 9 solvable).
    bool feasible = true;
    for (int k = 0; k <= 100 && feasible; ++k) feasible = flat_.evaluate(fo(0.01 * k)).status.ok();
    if (!feasible) continue;
    ++tested;
    double pos = 0.0, att = 0.0;
    RoundTrip(flat_, dyn_, fo, 1.0, &pos, &att);
    EXPECT_LT(pos, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-3) << "sample " << n;
    EXPECT_LT(att, 1e-7) << "sample " << n;  // what RK4 at 1 ms actually achieves
    EXPECT_LT(pos, 1e-7) << "sample " << n;
  }
  EXPECT_EQ(tested, 6);
}

TEST_F(FlatnessTest, TerrestrialConstraintsHoldExactly) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    FlatOutput f;
    f.mode = Mode::kTerrestrial;
    f.direction = n % 2 == 0 ? 1 : -1;
    f.p_W = Vec3(5 * U(rng), 5 * U(rng), 0.3 * U(rng));  // the input z is ignored on the ground
    f.v_W = Vec3(2 * U(rng), 2 * U(rng), 0.1 * U(rng));
    f.a_W = Vec3(2 * U(rng), 2 * U(rng), U(rng));
    f.j_W = Vec3(U(rng), U(rng), U(rng));
    f.s_W = Vec3(U(rng), U(rng), U(rng));
    f.thrust_N = 4.5 + U(rng);
    f.thrust_dot_Nps = U(rng);
    f.thrust_ddot_Nps2 = U(rng);
    const FlatState s = flat_.evaluate(f);
    const Eigen::Matrix3d R = test::RotationOf(s.x.segment<4>(kQuat));
    EXPECT_LT(std::abs(s.x.segment<3>(kVel).dot(R.col(1))), 1e-9);  // lateral body velocity
    EXPECT_LT(std::abs(R(2, 1)), 1e-9);                             // roll (y_B horizontal)
    EXPECT_EQ(s.x[kPos + 2], vp_.contact_height_m());               // p_z at contact height
    EXPECT_EQ(s.x[kVel + 2], 0.0);
    // Roll rate: angular velocity about the horizontal heading axis.
    const Vec3 w_W = R * s.x.segment<3>(kOmega);
    const Vec3 x_C(std::cos(s.psi_rad), std::sin(s.psi_rad), 0.0);
    EXPECT_LT(std::abs(w_W.dot(x_C)), 1e-9);
    // The model reproduces the reference accelerations at the reference state and input.
    if (s.status.ok()) {
      const State xdot = dyn_.derivative(s.x, s.u, Mode::kTerrestrial);
      EXPECT_LT((xdot.segment<3>(kVel) - Vec3(f.a_W.x(), f.a_W.y(), 0.0)).norm(), 1e-9) << n;
      EXPECT_LT((xdot.segment<3>(kOmega) - s.alpha_B).norm(), 1e-9) << n;
      EXPECT_NEAR(dyn_.normal_force_N(s.x, s.u), s.normal_force_N, 1e-9);
      EXPECT_NEAR(dyn_.contact_forces(s.x, s.u).lateral_force_N, s.lateral_force_N, 1e-9);
    }
  }
}

TEST_F(FlatnessTest, AerialModelReproducesReferenceAccelerations) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    FlatOutput f;
    f.mode = Mode::kAerial;
    f.direction = n % 2 == 0 ? 1 : -1;
    f.v_W = Vec3(2 * U(rng), 2 * U(rng), U(rng));
    f.a_W = Vec3(3 * U(rng), 3 * U(rng), 3 * U(rng));
    f.j_W = Vec3(3 * U(rng), 3 * U(rng), 3 * U(rng));
    f.s_W = Vec3(3 * U(rng), 3 * U(rng), 3 * U(rng));
    const FlatState s = flat_.evaluate(f);
    if (!s.status.ok()) continue;
    const State xdot = dyn_.derivative(s.x, s.u, Mode::kAerial);
    EXPECT_LT((xdot.segment<3>(kVel) - f.a_W).norm(), 1e-9) << n;
    EXPECT_LT((xdot.segment<3>(kOmega) - s.alpha_B).norm(), 1e-9) << n;
    EXPECT_NEAR(s.u[kThrust], vp_.mass_kg * (f.a_W + vp_.gravity_mps2 * Vec3::UnitZ()).norm(), 1e-12);
  }
}

// omega_B, alpha_B and T_dot against finite differences of the map's own outputs in time.
TEST_F(FlatnessTest, RatesMatchTimeFiniteDifferences) {
  std::mt19937 rng(26);
  for (Mode mode : {Mode::kAerial, Mode::kTerrestrial}) {
    for (int n = 0; n < 10; ++n) {
      const Quintic q = RandomQuintic(&rng, mode == Mode::kTerrestrial, vp_.contact_height_m());
      const int eta = n % 2 == 0 ? 1 : -1;
      auto at = [&](double t) {
        FlatOutput f = FlatAt(q, t, mode, eta);
        f.thrust_N = 4.5 + 0.3 * t * t;  // terrestrial schedule
        f.thrust_dot_Nps = 0.6 * t;
        f.thrust_ddot_Nps2 = 0.6;
        return flat_.evaluate(f);
      };
      const double t = 0.4, h = 1e-5;
      const FlatState s = at(t), sp = at(t + h), sm = at(t - h);
      ASSERT_TRUE(s.status.ok()) << s.status.ToString();
      const Eigen::Matrix3d Rdot = (sp.R_WB - sm.R_WB) / (2 * h);
      const Eigen::Matrix3d W = s.R_WB.transpose() * Rdot;  // [w_B]x
      const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((w_fd - s.x.segment<3>(kOmega)).norm(), 1e-6) << ToString(mode) << " " << n;
      const Vec3 alpha_fd = (sp.x.segment<3>(kOmega) - sm.x.segment<3>(kOmega)) / (2 * h);
      EXPECT_LT((alpha_fd - s.alpha_B).norm(), 1e-5) << ToString(mode) << " " << n;
      EXPECT_NEAR((sp.u[kThrust] - sm.u[kThrust]) / (2 * h), s.thrust_dot_Nps, 1e-6);
      EXPECT_NEAR((sp.thrust_dot_Nps - sm.thrust_dot_Nps) / (2 * h), s.thrust_ddot_Nps2, 1e-5);
      EXPECT_NEAR((sp.psi_rad - sm.psi_rad) / (2 * h), s.psi_dot_radps, 1e-6);
      EXPECT_NEAR((sp.psi_dot_radps - sm.psi_dot_radps) / (2 * h), s.psi_ddot_radps2, 1e-5);
      if (mode == Mode::kTerrestrial) {
        // Pitch of eq. 9 and its rate: w_B y = theta_dot on the ground.
        EXPECT_NEAR((sp.pitch_rad - sm.pitch_rad) / (2 * h), s.x[kOmega + 1], 1e-6);
      }
    }
  }
}

TEST_F(FlatnessTest, BackwardDrivingPointsTheNoseAgainstTheVelocity) {
  FlatOutput f;
  f.mode = Mode::kTerrestrial;
  f.direction = -1;
  f.v_W = Vec3(1.0, 1.0, 0.0);
  f.a_W = Vec3(0.5, 0.5, 0.0);  // speeding up backwards: thrust must tilt towards the motion
  f.thrust_N = 4.5;
  const FlatState s = flat_.evaluate(f);
  EXPECT_TRUE(s.status.ok()) << s.status.ToString();
  EXPECT_NEAR(s.psi_rad, std::atan2(-1.0, -1.0), 1e-12);
  const Eigen::Matrix3d& R = s.R_WB;
  EXPECT_NEAR(R.col(0).dot(f.v_W.normalized()), -std::cos(s.pitch_rad), 1e-12);  // x_B against v
  // Accelerating along -x_C needs a negative pitch (thrust tilted backwards) of asin(m a_l / T).
  EXPECT_NEAR(s.pitch_rad, std::asin(-0.91 * std::sqrt(0.5) / 4.5), 1e-12);
  EXPECT_GT(R.col(2).dot(f.a_W), 0.0);
  const State xdot = dyn_.derivative(s.x, s.u, Mode::kTerrestrial);
  EXPECT_LT((xdot.segment<3>(kVel) - f.a_W).norm(), 1e-12);
}

TEST_F(FlatnessTest, StandstillHoldsTheHintedHeading) {
  for (Mode mode : {Mode::kTerrestrial, Mode::kAerial}) {
    FlatOutput f;
    f.mode = mode;
    f.v_W = Vec3(1e-3, -1e-3, 0.0);  // below min_heading_speed_mps
    f.a_W = Vec3(0.3, 0.0, 0.0);
    f.j_W = Vec3(0.0, 0.5, 0.0);
    f.psi_hint_rad = 2.5;
    const FlatState s = flat_.evaluate(f);
    EXPECT_TRUE(s.status.heading_held);
    EXPECT_EQ(s.psi_rad, 2.5);
    EXPECT_EQ(s.psi_dot_radps, 0.0);
    EXPECT_TRUE(s.x.allFinite() && s.u.allFinite() && s.alpha_B.allFinite());
    if (mode == Mode::kTerrestrial) {
      // v projected on the held heading: no lateral body velocity even here.
      const Eigen::Matrix3d R = test::RotationOf(s.x.segment<4>(kQuat));
      EXPECT_LT(std::abs(s.x.segment<3>(kVel).dot(R.col(1))), 1e-15);
      EXPECT_LT(std::abs(R(2, 1)), 1e-15);
    }
    // Without a hint: heading 0, still finite.
    f.psi_hint_rad = std::nan("");
    const FlatState s0 = flat_.evaluate(f);
    EXPECT_EQ(s0.psi_rad, 0.0);
    EXPECT_TRUE(s0.x.allFinite() && s0.u.allFinite());
  }
}

TEST_F(FlatnessTest, FreeFallIsThrustSingular) {
  FlatOutput f;
  f.mode = Mode::kAerial;
  f.v_W = Vec3(1.0, 0.0, -2.0);
  f.a_W = Vec3(0.0, 0.0, -9.81);
  f.j_W = Vec3(0.1, 0.2, 0.3);
  const FlatState s = flat_.evaluate(f);
  EXPECT_TRUE(s.status.thrust_singular);
  EXPECT_NEAR(s.u[kThrust], 0.0, 1e-12);
  EXPECT_TRUE(s.x.allFinite() && s.u.allFinite() && s.alpha_B.allFinite());
  EXPECT_NEAR(s.x[kOmega], 0.0, 0.0);
  EXPECT_NEAR(s.x[kOmega + 1], 0.0, 0.0);
  EXPECT_LT((s.R_WB.col(2) - Vec3::UnitZ()).norm(), 1e-12);  // fallback thrust direction
}

TEST_F(FlatnessTest, InfeasibleTerrestrialCasesAreFlagged) {
  FlatOutput f;
  f.mode = Mode::kTerrestrial;
  f.v_W = Vec3(1.0, 0.0, 0.0);
  f.a_W = Vec3(6.0, 0.0, 0.0);  // m a_l = 5.5 N > T = 4.5 N
  f.thrust_N = 4.5;
  FlatState s = flat_.evaluate(f);
  EXPECT_TRUE(s.status.thrust_insufficient);
  EXPECT_TRUE(s.x.allFinite() && s.u.allFinite());
  f.a_W = Vec3(0.5, 0.0, 0.0);
  f.thrust_N = 12.0;  // vertical thrust above m g: the ground would have to pull
  s = flat_.evaluate(f);
  EXPECT_TRUE(s.status.lift_off);
  EXPECT_LT(s.normal_force_N, 0.0);
  EXPECT_EQ(s.status.ToString(), "lift_off");
}

TEST_F(FlatnessTest, AttitudeSingularWhenThrustAlongHeading) {
  FlatOutput f;
  f.mode = Mode::kAerial;
  f.heading = HeadingSource::kGiven;
  f.psi_rad = 0.0;
  f.a_W = Vec3(5.0, 0.0, -9.81);  // thrust horizontal along x_C
  const FlatState s = flat_.evaluate(f);
  EXPECT_TRUE(s.status.attitude_singular);
  EXPECT_TRUE(s.x.allFinite() && s.u.allFinite());
  EXPECT_LT((s.R_WB.transpose() * s.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST_F(FlatnessTest, HeadingWrapIsContinuousWithAHint) {
  for (Mode mode : {Mode::kTerrestrial, Mode::kAerial}) {
    // Velocity direction crossing the -x axis (psi = +-pi) while turning left.
    FlatOutput f;
    f.mode = mode;
    f.a_W = Vec3(0.0, -0.5, 0.0);
    double prev_psi = 0.0, first_psi = 0.0;
    Eigen::Vector4d prev_q = Eigen::Vector4d::Zero();
    Vec3 prev_w = Vec3::Zero();
    for (int k = -5; k <= 5; ++k) {
      f.v_W = Vec3(-1.0, 1e-3 * k, 0.0);
      f.psi_hint_rad = k == -5 ? 3.14159 : prev_psi;
      const FlatState s = flat_.evaluate(f);
      if (k == -5) first_psi = s.psi_rad;
      if (k > -5) {
        EXPECT_LT(std::abs(s.psi_rad - prev_psi), 2e-3) << k;
        EXPECT_LT((s.x.segment<4>(kQuat) - prev_q).norm(), 2e-3) << k;
        EXPECT_LT((s.x.segment<3>(kOmega) - prev_w).norm(), 2e-3) << k;
      }
      prev_psi = s.psi_rad;
      prev_q = s.x.segment<4>(kQuat);
      prev_w = s.x.segment<3>(kOmega);
    }
    // v_y from -0.005 to +0.005 at v_x = -1: psi from pi + 0.005 down to pi - 0.005 on the hint's
    // branch, instead of jumping from -pi + 0.005 to pi - 0.005.
    EXPECT_NEAR(first_psi, kPi + 0.005, 1e-4);
    EXPECT_NEAR(prev_psi, kPi - 0.005, 1e-4);
  }
}

TEST_F(FlatnessTest, TerrestrialThrustDefaultsToTheMapsConstant) {
  FlatnessParams params;
  params.terrestrial_thrust_N = 6.0;
  const FlatnessMap map(vp_, params);
  FlatOutput f;
  f.mode = Mode::kTerrestrial;
  f.v_W = Vec3(1.0, 0.0, 0.0);
  f.a_W = Vec3(1.0, 0.0, 0.0);
  f.thrust_dot_Nps = 5.0;  // ignored with the constant
  const FlatState s = map.evaluate(f);
  EXPECT_EQ(s.u[kThrust], 6.0);
  EXPECT_EQ(s.thrust_dot_Nps, 0.0);
  EXPECT_NEAR(s.pitch_rad, std::asin(0.91 / 6.0), 1e-12);
  EXPECT_NEAR(s.normal_force_N, 0.91 * 9.81 - 6.0 * std::cos(s.pitch_rad), 1e-12);
}

TEST_F(FlatnessTest, InvalidParamsThrowNamingTheField) {
  FlatnessParams p;
  p.min_heading_speed_mps = 0.0;
  try {
    FlatnessMap m(vp_, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_heading_speed_mps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tabv::model
