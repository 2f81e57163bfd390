#include "tabv/model/trajectory.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "tabv/model/dynamics.hpp"
#include "test_util.hpp"

namespace tabv::model {
namespace {

using test::AttitudeError;
using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

double Binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Piece from coefficients b_k of (tau - tau0)^k, converted to the power basis of tau.
TrajectoryPiece PieceAround(const std::array<Vec3, 6>& b, double tau0, double duration, Mode mode, int eta) {
  TrajectoryPiece p;
  p.duration_s = duration;
  p.mode = mode;
  p.direction = eta;
  for (int j = 0; j < 6; ++j) {
    Vec3 a = Vec3::Zero();
    for (int k = j; k < 6; ++k) a += b[static_cast<std::size_t>(k)] * Binomial(k, j) * std::pow(-tau0, k - j);
    p.coeffs[static_cast<std::size_t>(j)] = a;
  }
  return p;
}

// Taylor coefficients (d_k / k!, k = 0..4) of derivatives d[0..4] plus a free fifth-order coefficient.
std::array<Vec3, 6> Taylor(const Vec3 d[5], const Vec3& c5) {
  return {d[0], d[1], d[2] / 2.0, d[3] / 6.0, d[4] / 24.0, c5};
}

// Open-loop integration of the model with the trajectory's reference inputs (RK4, 1 ms, the mode of
// each step from the trajectory); largest position error against the polynomial and attitude error
// against x_ref.
void RoundTrip(const Trajectory& traj, const UnifiedDynamics& dyn, double* max_pos, double* max_att) {
  const double dt = 1e-3;
  const int steps = static_cast<int>(std::lround(traj.duration_s() / dt));
  State x = traj.evaluate(0.0).ref.x;
  *max_pos = 0.0;
  *max_att = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Mode mode = traj.mode_at(t + 0.5 * dt);
    const Input u0 = traj.evaluate(t).ref.u, um = traj.evaluate(t + 0.5 * dt).ref.u, u1 = traj.evaluate(t + dt).ref.u;
    const State k1 = dyn.derivative(x, u0, mode);
    const State k2 = dyn.derivative(x + 0.5 * dt * k1, um, mode);
    const State k3 = dyn.derivative(x + 0.5 * dt * k2, um, mode);
    const State k4 = dyn.derivative(x + dt * k3, u1, mode);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.segment<4>(kQuat).normalize();
    const TrajectorySample s = traj.evaluate(t + dt);
    Vec3 p_poly = s.flat.p_W;
    *max_pos = std::max(*max_pos, (x.segment<3>(kPos) - p_poly).norm());
    *max_att = std::max(*max_att, AttitudeError(x.segment<4>(kQuat), s.ref.x.segment<4>(kQuat)));
  }
}

class TrajectoryTest : public ::testing::Test {
 protected:
  VehicleParams vp_;
  UnifiedDynamics dyn_{vp_};

  // Terrestrial piece along heading direction d (unit, horizontal) with lateral offset c_l (tau - tau0)^5,
  // which leaves zero lateral acceleration (and two derivatives) at tau0.
  TrajectoryPiece GroundPiece(const Vec3& p0, const Vec3& d, double v0, double a0, double j0, double c_l, double tau0,
                              double duration, int eta) const {
    const Vec3 n(-d.y(), d.x(), 0.0);
    TrajectoryPiece along = PieceAround({p0, v0 * d, 0.5 * a0 * d, j0 / 6.0 * d, Vec3::Zero(), Vec3::Zero()}, 0.0,
                                        duration, Mode::kTerrestrial, eta);
    const TrajectoryPiece lateral =
        PieceAround({Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), c_l * n}, tau0, duration,
                    Mode::kTerrestrial, eta);
    for (std::size_t k = 0; k < 6; ++k) along.coeffs[k] += lateral.coeffs[k];
    along.coeffs[0].z() = vp_.contact_height_m();
    return along;
  }
};

TEST_F(TrajectoryTest, RejectsBadPiecesNamingThem) {
  auto message = [&](std::vector<TrajectoryPiece> pieces) {
    try {
      Trajectory t(std::move(pieces), YawPolicy::kAlongVelocity, 0.0, vp_);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({}), "Trajectory: no pieces");
  TrajectoryPiece good;
  good.duration_s = 1.0;
  TrajectoryPiece bad = good;
  bad.duration_s = 0.0;
  EXPECT_EQ(message({good, bad}).rfind("Trajectory: piece 1: duration_s", 0), 0u);
  bad = good;
  bad.direction = 0;
  EXPECT_EQ(message({bad}).rfind("Trajectory: piece 0: direction must be +1 or -1", 0), 0u);
  bad = good;
  bad.coeffs[3].y() = std::nan("");
  EXPECT_EQ(message({good, good, bad}).rfind("Trajectory: piece 2: coeffs[3] is not finite", 0), 0u);
}

TEST_F(TrajectoryTest, EvaluatesThePolynomialsPieceByPiece) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<TrajectoryPiece> pieces(3);
  for (auto& p : pieces) {
    p.duration_s = 0.5 + 0.5 * (U(rng) + 1.0);
    for (auto& c : p.coeffs) c = Vec3(U(rng), U(rng), U(rng));
    p.coeffs[1] += Vec3(2.0, 0.0, 0.0);
  }
  const Trajectory traj(pieces, YawPolicy::kAlongVelocity, 0.0, vp_);
  EXPECT_NEAR(traj.duration_s(), pieces[0].duration_s + pieces[1].duration_s + pieces[2].duration_s, 1e-15);
  const double t = pieces[0].duration_s + 0.3;  // inside piece 1
  const TrajectorySample s = traj.evaluate(t);
  EXPECT_EQ(s.piece_index, 1);
  EXPECT_NEAR(s.piece_time_s, 0.3, 1e-12);
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  for (int k = 0; k < 6; ++k) {
    p += pieces[1].coeffs[static_cast<std::size_t>(k)] * std::pow(0.3, k);
    if (k > 0) v += k * pieces[1].coeffs[static_cast<std::size_t>(k)] * std::pow(0.3, k - 1);
  }
  EXPECT_LT((s.flat.p_W - p).norm(), 1e-12);
  EXPECT_LT((s.flat.v_W - v).norm(), 1e-12);
  EXPECT_LT((s.ref.x.segment<3>(kPos) - p).norm(), 1e-12);  // aerial: x_ref position = p
  // Boundaries and clamping.
  EXPECT_EQ(traj.evaluate(pieces[0].duration_s).piece_index, 1);
  EXPECT_EQ(traj.evaluate(traj.duration_s()).piece_index, 2);
  EXPECT_FALSE(traj.evaluate(traj.duration_s()).clamped);
  EXPECT_TRUE(traj.evaluate(traj.duration_s() + 1.0).clamped);
  EXPECT_TRUE(traj.evaluate(-1.0).clamped);
  EXPECT_EQ(traj.evaluate(-1.0).t_s, 0.0);
  const TrajectorySample nan = traj.evaluate(std::nan(""));
  EXPECT_TRUE(nan.clamped);
  EXPECT_EQ(nan.t_s, 0.0);
  EXPECT_TRUE(nan.ref.x.allFinite());
  EXPECT_TRUE(traj.evaluate(std::numeric_limits<double>::infinity()).ref.x.allFinite());
}

// Continuity of the reference across t_b: states, inputs and angular accelerations.
void ExpectContinuousAt(const Trajectory& traj, double t_b) {
  const double eps = 1e-7;
  const TrajectorySample a = traj.evaluate(t_b - eps), b = traj.evaluate(t_b + eps);
  ASSERT_NE(a.mode, b.mode);
  EXPECT_LT((a.ref.x - b.ref.x).cwiseAbs().maxCoeff(), 1e-5) << (a.ref.x - b.ref.x).transpose();
  EXPECT_LT((a.ref.u - b.ref.u).cwiseAbs().maxCoeff(), 1e-5) << (a.ref.u - b.ref.u).transpose();
  EXPECT_LT((a.ref.alpha_B - b.ref.alpha_B).cwiseAbs().maxCoeff(), 1e-4);
}

TEST_F(TrajectoryTest, TakeoffIsContinuousAndTheModelFollowsIt) {
  for (int eta : {1, -1}) {
    const double D0 = 0.6, D1 = 0.6;
    const Vec3 d = Vec3(std::cos(0.8), std::sin(0.8), 0.0);  // direction of motion
    const Vec3 n(-d.y(), d.x(), 0.0);
    const TrajectoryPiece ground = GroundPiece(Vec3(1, 2, 0), d, 1.0, 0.8, -0.5, 0.6, D0, D0, eta);
    Vec3 e[5];
    const Trajectory first({ground}, YawPolicy::kAlongVelocity, 0.0, vp_);
    first.flat_derivatives(D0, e);
    const TrajectoryPiece air =
        PieceAround(Taylor(e, 0.3 * d + 0.8 * n + 1.0 * Vec3::UnitZ()), 0.0, D1, Mode::kAerial, eta);
    const Trajectory traj({ground, air}, YawPolicy::kAlongVelocity, 0.0, vp_);

    // The thrust schedule: T_c far from the boundary, the aerial thrust m |a + g e3| at it.
    double T, Td, Tdd;
    traj.terrestrial_thrust(0.1, &T, &Td, &Tdd);
    EXPECT_EQ(T, traj.flatness().params().terrestrial_thrust_N);
    traj.terrestrial_thrust(D0, &T, &Td, &Tdd);
    EXPECT_NEAR(T, vp_.mass_kg * (e[2] + vp_.gravity_mps2 * Vec3::UnitZ()).norm(), 1e-12);
    // At the takeoff the ground carries nothing any more.
    EXPECT_NEAR(traj.evaluate(D0 - 1e-9).ref.normal_force_N, 0.0, 1e-6);
    EXPECT_GT(traj.evaluate(0.5 * D0).ref.normal_force_N, 0.0);

    ExpectContinuousAt(traj, D0);
    double pos = 0.0, att = 0.0;
    RoundTrip(traj, dyn_, &pos, &att);
    EXPECT_LT(pos, 1e-3) << "eta " << eta;
    EXPECT_LT(att, 1e-3) << "eta " << eta;
    EXPECT_LT(pos, 1e-9) << "eta " << eta;  // what RK4 at 1 ms actually achieves
    EXPECT_LT(att, 1e-7) << "eta " << eta;
  }
}

TEST_F(TrajectoryTest, LandingIsContinuousAndTheModelFollowsIt) {
  for (int eta : {1, -1}) {
    const double D0 = 0.6, D1 = 0.6;
    const Vec3 d = Vec3(std::cos(-2.0), std::sin(-2.0), 0.0);
    const Vec3 n(-d.y(), d.x(), 0.0);
    const TrajectoryPiece ground = GroundPiece(Vec3(0, 0, 0), d, 1.2, -0.6, 0.4, -0.5, 0.0, D1, eta);
    Vec3 e[5];
    const Trajectory second({ground}, YawPolicy::kAlongVelocity, 0.0, vp_);
    second.flat_derivatives(0.0, e);
    // Aerial approach ending in the ground piece's initial derivatives; z = h_c - (tau - D0)^5 > h_c before.
    const TrajectoryPiece air =
        PieceAround(Taylor(e, -0.4 * d + 0.6 * n - 1.0 * Vec3::UnitZ()), D0, D0, Mode::kAerial, eta);
    const Trajectory traj({air, ground}, YawPolicy::kAlongVelocity, 0.0, vp_);
    EXPECT_GT(traj.evaluate(0.0).flat.p_W.z(), vp_.contact_height_m() + 0.05);
    ExpectContinuousAt(traj, D0);
    double pos = 0.0, att = 0.0;
    RoundTrip(traj, dyn_, &pos, &att);
    EXPECT_LT(pos, 1e-3) << "eta " << eta;
    EXPECT_LT(att, 1e-3) << "eta " << eta;
    EXPECT_LT(pos, 1e-9) << "eta " << eta;  // what RK4 at 1 ms actually achieves
    EXPECT_LT(att, 1e-7) << "eta " << eta;
  }
}

TEST_F(TrajectoryTest, StartFromRestHoldsTheDepartureHeading) {
  // p(t) = p0 + d t^3: at rest at t = 0 (v = a = 0), leaving along d.
  const Vec3 d(std::cos(2.0), std::sin(2.0), 0.0);
  TrajectoryPiece p;
  p.duration_s = 1.0;
  p.mode = Mode::kTerrestrial;
  p.coeffs[0] = Vec3(0, 0, vp_.contact_height_m());
  p.coeffs[3] = d;
  const Trajectory traj({p}, YawPolicy::kAlongVelocity, -1.0, vp_);
  const TrajectorySample s0 = traj.evaluate(0.0);
  EXPECT_TRUE(s0.ref.status.heading_held);
  EXPECT_NEAR(s0.ref.psi_rad, 2.0, 1e-9);  // the heading it departs with, not yaw_rad
  EXPECT_TRUE(s0.ref.x.allFinite() && s0.ref.u.allFinite());
  // No jump where the speed crosses the threshold (3 t^2 = 0.02 at t = 0.0816 s).
  double prev = s0.ref.psi_rad;
  for (int k = 1; k <= 200; ++k) {
    const TrajectorySample s = traj.evaluate(k * 1e-3);
    EXPECT_LT(std::abs(s.ref.psi_rad - prev), 1e-9) << k;
    prev = s.ref.psi_rad;
  }
  EXPECT_FALSE(traj.evaluate(0.2).ref.status.heading_held);
  // A trajectory that never moves uses yaw_rad.
  TrajectoryPiece still;
  still.duration_s = 1.0;
  still.mode = Mode::kTerrestrial;
  const Trajectory rest({still}, YawPolicy::kAlongVelocity, -1.0, vp_);
  EXPECT_EQ(rest.evaluate(0.5).ref.psi_rad, -1.0);
}

TEST_F(TrajectoryTest, StopAndReverseHoldsTheLastHeading) {
  // Forward along +x, stopping at t = 1 (v = a = 0), then backwards (eta = -1) along -x.
  TrajectoryPiece fwd;
  fwd.duration_s = 1.0;
  fwd.mode = Mode::kTerrestrial;
  // x(t) = 1 - (1 - t)^3 -> v = 3 (1 - t)^2, a = -6 (1 - t): at rest at t = 1 only in v.
  fwd.coeffs[0] = Vec3(0, 0, vp_.contact_height_m());
  fwd.coeffs[1] = Vec3(3, 0, 0);
  fwd.coeffs[2] = Vec3(-3, 0, 0);
  fwd.coeffs[3] = Vec3(1, 0, 0);
  TrajectoryPiece back;
  back.duration_s = 1.0;
  back.mode = Mode::kTerrestrial;
  back.direction = -1;
  back.coeffs[0] = Vec3(1, 0, vp_.contact_height_m());
  back.coeffs[3] = Vec3(-1, 0, 0);  // x = 1 - tau^3
  const Trajectory traj({fwd, back}, YawPolicy::kAlongVelocity, 0.0, vp_);
  double prev = traj.evaluate(0.0).ref.psi_rad;
  EXPECT_NEAR(prev, 0.0, 1e-12);
  bool held = false;
  for (int k = 1; k <= 2000; ++k) {
    const TrajectorySample s = traj.evaluate(k * 1e-3);
    held = held || s.ref.status.heading_held;
    EXPECT_LT(std::abs(s.ref.psi_rad - prev), 1e-6) << k;  // the nose keeps pointing along +x
    prev = s.ref.psi_rad;
  }
  EXPECT_TRUE(held);
  const TrajectorySample s = traj.evaluate(1.5);
  EXPECT_LT(s.ref.x[kVel], 0.0);              // moving backwards ...
  EXPECT_LT(std::abs(s.ref.psi_rad), 1e-12);  // ... with the nose along +x
  EXPECT_GT(s.ref.R_WB(0, 0), 0.0);
}

TEST_F(TrajectoryTest, TurnThroughTheHeadingWrapIsContinuous) {
  // v = (-1, -1 + 2 t): the heading turns from -135 deg through 180 deg to +135 deg (a right turn, so
  // the continuous heading goes from -2.36 to -3.93 rad). Second piece: a C^4 continuation.
  TrajectoryPiece a;
  a.duration_s = 1.0;
  a.mode = Mode::kTerrestrial;
  a.coeffs[0] = Vec3(0, 0, vp_.contact_height_m());
  a.coeffs[1] = Vec3(-1, -1, 0);
  a.coeffs[2] = Vec3(0, 1, 0);
  a.coeffs[3] = Vec3(0.05, -0.02, 0);
  Vec3 e[5];
  Trajectory(std::vector<TrajectoryPiece>{a}, YawPolicy::kAlongVelocity, 0.0, vp_).flat_derivatives(1.0, e);
  const TrajectoryPiece b = PieceAround(Taylor(e, Vec3(0.02, -0.03, 0)), 0.0, 0.5, Mode::kTerrestrial, 1);
  const Trajectory traj({a, b}, YawPolicy::kAlongVelocity, 0.0, vp_);
  TrajectorySample prev = traj.evaluate(0.0);
  EXPECT_NEAR(prev.ref.psi_rad, -0.75 * kPi, 1e-12);
  for (int k = 1; k <= 1500; ++k) {
    const TrajectorySample s = traj.evaluate(k * 1e-3);
    EXPECT_LT(std::abs(s.ref.psi_rad - prev.ref.psi_rad), 5e-3) << k;
    EXPECT_LT((s.ref.x.segment<4>(kQuat) - prev.ref.x.segment<4>(kQuat)).norm(), 5e-3) << k;
    EXPECT_LT((s.ref.x.segment<3>(kOmega) - prev.ref.x.segment<3>(kOmega)).norm(), 5e-3) << k;
    prev = s;
  }
  EXPECT_LT(traj.evaluate(1.0).ref.psi_rad, -kPi - 0.5);  // past -pi, not wrapped to +pi
  double pos = 0.0, att = 0.0;
  RoundTrip(traj, dyn_, &pos, &att);
  EXPECT_LT(pos, 1e-3);
  EXPECT_LT(att, 1e-3);
}

TEST_F(TrajectoryTest, ConstantYawInTheAir) {
  TrajectoryPiece p;
  p.duration_s = 1.0;
  p.coeffs[0] = Vec3(0, 0, 1);
  p.coeffs[1] = Vec3(1, 1, 0);
  const Trajectory traj({p}, YawPolicy::kConstant, 0.7, vp_);
  const TrajectorySample s = traj.evaluate(0.5);
  EXPECT_EQ(s.flat.heading, HeadingSource::kGiven);
  EXPECT_NEAR(s.ref.psi_rad, 0.7, 1e-15);
  EXPECT_LT((s.ref.R_WB - Eigen::AngleAxisd(0.7, Vec3::UnitZ()).toRotationMatrix()).norm(), 1e-12);
  EXPECT_NEAR(s.ref.u[kThrust], vp_.hover_thrust_N(), 1e-12);
}

// Found by fuzz/fuzz_trajectory (corpus: regression_many_long_pieces.yaml): 901 pieces of 1e6 s
// made a heading table of 1.8e7 samples (1.5 s, 160 MB from a 4 KB file; the int sample count
// overflows from about 110000 such pieces). The table is bounded in total now.
TEST_F(TrajectoryTest, ManyLongPiecesBuildQuicklyWithTheirHeading) {
  TrajectoryPiece p;
  p.duration_s = 1e6;
  p.coeffs[0] = Vec3(0, 0, 1);
  p.coeffs[1] = Vec3(1, 1, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const Trajectory traj(std::vector<TrajectoryPiece>(901, p), YawPolicy::kAlongVelocity, 0.0, vp_);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
  for (double t : {0.0, 123456.7, 4.5e8, traj.duration_s()}) {
    EXPECT_NEAR(traj.evaluate(t).ref.psi_rad, 0.25 * kPi, 1e-9) << t;
  }
}

}  // namespace
}  // namespace tabv::model
