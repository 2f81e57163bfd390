// Every cost term of the back end on its own: analytic gradient with respect to the waypoints q and
// durations T against central finite differences; heading rate and acceleration (eqs. 25-26)
// against numerical differentiation of the sampled heading.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tabv/planner/minco_refiner.hpp"

namespace tabv::planner {
namespace {

struct Fixture {
  RefinerProblem problem;
  PrimitiveField field{Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, -1), Eigen::Vector3d(10, 10, 5))};
  PlannerLimits limits;
  RefinerOptions options;
};

// A wiggly 6-piece trajectory with terrestrial and aerial pieces, obstacles close to it and tight
// limits, so that every term is active at many samples.
Fixture MakeFixture() {
  Fixture f;
  const int m = 6;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  f.problem.head = Pva::Zero();
  f.problem.head.col(0) = Eigen::Vector3d(0.0, 0.0, 0.12);
  f.problem.head.col(1) = Eigen::Vector3d(0.5, 0.1, 0.0);
  f.problem.head.col(2) = Eigen::Vector3d(0.3, 0.0, 0.0);
  f.problem.tail = Pva::Zero();
  f.problem.tail.col(0) = Eigen::Vector3d(6.0, 1.0, 0.12);
  f.problem.waypoints.resize(3, m - 1);
  for (int i = 0; i < m - 1; ++i) {
    f.problem.waypoints.col(i) =
        Eigen::Vector3d(1.0 * (i + 1) + u(rng), 0.8 * std::sin(i + 1.0) + u(rng), 0.3 + u(rng));
  }
  f.problem.durations = Eigen::VectorXd::Constant(m, 0.9);
  for (int i = 0; i < m; ++i) f.problem.durations[i] += 0.5 * u(rng);
  f.problem.modes = {Mode::kTerrestrial, Mode::kTerrestrial, Mode::kAerial,
                     Mode::kAerial,      Mode::kTerrestrial, Mode::kTerrestrial};
  f.problem.directions = std::vector<int>(m, 1);
  f.field.add_cylinder({Eigen::Vector2d(2.0, 0.9), 0.4, 0.0, 2.0});
  f.field.add_box({Eigen::Vector3d(3.5, -1.0, 0.0), Eigen::Vector3d(3.8, 0.0, 0.8)});
  f.limits.max_speed_mps = 0.8;
  f.limits.max_accel_mps2 = 0.8;
  f.limits.max_heading_rate_radps = 0.3;
  f.limits.max_heading_accel_radps2 = 0.3;
  f.limits.safety_distance_m = 1.0;
  f.limits.vehicle_radius_m = 0.3;
  f.options.min_heading_speed_mps = 0.05;
  return f;
}

void CheckGradient(const CostMask& mask, const char* name, double max_flight_height_m = 3.0,
                   double map_max_y_m = 10.0) {
  Fixture f = MakeFixture();
  f.limits.max_flight_height_m = max_flight_height_m;
  if (map_max_y_m != 10.0) {
    PrimitiveField cut(Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, -1), Eigen::Vector3d(10, map_max_y_m, 5)));
    for (const CylinderObstacle& c : f.field.cylinders()) cut.add_cylinder(c);
    for (const BoxObstacle& b : f.field.boxes()) cut.add_box(b);
    f.field = cut;
  }
  TrajectoryCost cost(f.options, f.limits, 0.12, &f.field, f.problem, mask);
  Eigen::Matrix3Xd gq;
  Eigen::VectorXd gT;
  CostTerms terms;
  const double value = cost.evaluate(f.problem.waypoints, f.problem.durations, &gq, &gT, &terms);
  ASSERT_GT(value, 0.0) << name << ": the term must be active for the check to mean anything";
  auto eval = [&](const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
    return cost.evaluate(q, T, nullptr, nullptr);
  };
  const double h = 1e-6;
  double max_abs = 0.0;
  for (int i = 0; i < gq.cols(); ++i) {
    for (int d = 0; d < 3; ++d) {
      Eigen::Matrix3Xd qp = f.problem.waypoints, qm = f.problem.waypoints;
      qp(d, i) += h;
      qm(d, i) -= h;
      const double fd = (eval(qp, f.problem.durations) - eval(qm, f.problem.durations)) / (2 * h);
      EXPECT_NEAR(gq(d, i), fd, 1e-4 * (1.0 + std::abs(fd))) << name << ": dK/dq(" << d << ", " << i << ")";
      max_abs = std::max(max_abs, std::abs(fd));
    }
  }
  for (int i = 0; i < gT.size(); ++i) {
    Eigen::VectorXd Tp = f.problem.durations, Tm = f.problem.durations;
    Tp[i] += h;
    Tm[i] -= h;
    const double fd = (eval(f.problem.waypoints, Tp) - eval(f.problem.waypoints, Tm)) / (2 * h);
    EXPECT_NEAR(gT[i], fd, 1e-4 * (1.0 + std::abs(fd))) << name << ": dK/dT(" << i << ")";
    max_abs = std::max(max_abs, std::abs(fd));
  }
  EXPECT_GT(max_abs, 1e-3) << name << ": gradient is trivially zero";
}

CostMask Only(bool t, bool s, bool c, bool n, bool e) { return CostMask{t, s, c, n, e}; }

TEST(CostGradientTest, TimeTerm) { CheckGradient(Only(true, false, false, false, false), "J_t"); }
TEST(CostGradientTest, StateTerm) { CheckGradient(Only(false, true, false, false, false), "J_s"); }
// The aerial pieces' waypoints are at 0.3 +- 0.4 m: with the band's top at 0.35 m the flight-band
// part of J_s is active above it (and below the ground body height, 0.12 m).
TEST(CostGradientTest, StateTermWithFlightBand) {
  Fixture f = MakeFixture();
  CostMask state_only = Only(false, true, false, false, false);
  TrajectoryCost wide(f.options, f.limits, 0.12, &f.field, f.problem, state_only);
  f.limits.max_flight_height_m = 0.35;
  TrajectoryCost low(f.options, f.limits, 0.12, &f.field, f.problem, state_only);
  ASSERT_GT(low.evaluate(f.problem.waypoints, f.problem.durations, nullptr, nullptr),
            wide.evaluate(f.problem.waypoints, f.problem.durations, nullptr, nullptr) + 1.0)
      << "the band's top must be crossed for the check to mean anything";
  CheckGradient(state_only, "J_s with the flight band", 0.35);
}
// The trajectory's y reaches about 1.2 m: with the map's bounds at y = 0.5 m the map-bounds part of
// J_s is active beyond them.
TEST(CostGradientTest, StateTermWithMapBounds) {
  Fixture f = MakeFixture();
  CostMask state_only = Only(false, true, false, false, false);
  TrajectoryCost wide(f.options, f.limits, 0.12, &f.field, f.problem, state_only);
  PrimitiveField cut(Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, -1), Eigen::Vector3d(10, 0.5, 5)));
  TrajectoryCost narrow(f.options, f.limits, 0.12, &cut, f.problem, state_only);
  ASSERT_GT(narrow.evaluate(f.problem.waypoints, f.problem.durations, nullptr, nullptr),
            wide.evaluate(f.problem.waypoints, f.problem.durations, nullptr, nullptr) + 1.0)
      << "the map's bounds must be crossed for the check to mean anything";
  CheckGradient(state_only, "J_s with the map bounds", 3.0, 0.5);
}
// J_c skips the query of a sample that stays within its last query's margin (the field's L1
// contract): after evaluations elsewhere, a cost object gives the same value and gradient as a
// fresh one.
TEST(CostGradientTest, CollisionTermSkipsQueriesExactly) {
  Fixture f = MakeFixture();
  const CostMask collision_only = Only(false, false, true, false, false);
  TrajectoryCost used(f.options, f.limits, 0.12, &f.field, f.problem, collision_only);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  Eigen::Matrix3Xd q = f.problem.waypoints;
  Eigen::VectorXd T = f.problem.durations;
  for (int step = 0; step < 20; ++step) {
    for (int k = 0; k < q.size(); ++k) q.data()[k] += n(rng);
    for (int i = 0; i < T.size(); ++i) T[i] = std::max(0.3, T[i] + n(rng));
    Eigen::Matrix3Xd gq_used, gq_fresh;
    Eigen::VectorXd gT_used, gT_fresh;
    const double v_used = used.evaluate(q, T, &gq_used, &gT_used);
    TrajectoryCost fresh(f.options, f.limits, 0.12, &f.field, f.problem, collision_only);
    const double v_fresh = fresh.evaluate(q, T, &gq_fresh, &gT_fresh);
    ASSERT_GT(v_fresh, 0.0);
    EXPECT_DOUBLE_EQ(v_used, v_fresh) << "step " << step;
    EXPECT_LT((gq_used - gq_fresh).cwiseAbs().maxCoeff(), 1e-12) << "step " << step;
    EXPECT_LT((gT_used - gT_fresh).cwiseAbs().maxCoeff(), 1e-12) << "step " << step;
  }
}
TEST(CostGradientTest, CollisionTerm) { CheckGradient(Only(false, false, true, false, false), "J_c"); }
TEST(CostGradientTest, NonholonomicTerm) { CheckGradient(Only(false, false, false, true, false), "J_n"); }
TEST(CostGradientTest, EnergyTerm) { CheckGradient(Only(false, false, false, false, true), "J_e"); }
TEST(CostGradientTest, AllTerms) { CheckGradient(CostMask(), "all"); }

// eqs. 25-26 against the heading atan2(eta v_y, eta v_x) of a sampled curve, differentiated numerically.
TEST(HeadingDerivativesTest, MatchNumericalDifferentiationOfHeading) {
  Fixture f = MakeFixture();
  MincoS3 minco;
  minco.set_conditions(f.problem.head, f.problem.tail, static_cast<int>(f.problem.durations.size()));
  minco.set_parameters(f.problem.waypoints, f.problem.durations);
  const double h = 1e-4;
  int checked = 0;
  for (int eta : {1, -1}) {
    auto heading = [&](int piece, double t) {
      const Eigen::Vector3d v = minco.derivative(piece, 1, t);
      return std::atan2(eta * v.y(), eta * v.x());
    };
    auto unwrap = [](double a, double ref) { return a + 2 * M_PI * std::round((ref - a) / (2 * M_PI)); };
    for (int i = 0; i < minco.num_pieces(); ++i) {
      for (double t = 0.1; t < f.problem.durations[i] - 0.1; t += 0.1) {
        const double p0 = heading(i, t);
        const double pp = unwrap(heading(i, t + h), p0), pm = unwrap(heading(i, t - h), p0);
        const double num_rate = (pp - pm) / (2 * h);
        const double num_acc = (pp - 2 * p0 + pm) / (h * h);
        double rate = 0.0, acc = 0.0;
        if (!heading_derivatives(minco.derivative(i, 1, t), minco.derivative(i, 2, t), minco.derivative(i, 3, t), 0.2,
                                 &rate, &acc)) {
          continue;
        }
        EXPECT_NEAR(rate, num_rate, 1e-6 * (1.0 + std::abs(num_rate)));
        EXPECT_NEAR(acc, num_acc, 1e-3 * (1.0 + std::abs(num_acc)));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

// The gradients of eqs. 25-26 with respect to v, a, j against finite differences.
TEST(HeadingDerivativesTest, PartialsMatchFiniteDifferences) {
  const Eigen::Vector3d v(0.7, -0.4, 0.2), a(0.3, 0.9, -0.1), j(-1.1, 0.5, 0.3);
  double w, wd;
  Eigen::Vector3d dw_dv, dw_da, dwd_dv, dwd_da, dwd_dj;
  ASSERT_TRUE(heading_derivatives(v, a, j, 0.01, &w, &wd, &dw_dv, &dw_da, &dwd_dv, &dwd_da, &dwd_dj));
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
    double wp, wdp, wm, wdm;
    heading_derivatives(v + e, a, j, 0.01, &wp, &wdp);
    heading_derivatives(v - e, a, j, 0.01, &wm, &wdm);
    EXPECT_NEAR(dw_dv[k], (wp - wm) / (2 * h), 1e-6);
    EXPECT_NEAR(dwd_dv[k], (wdp - wdm) / (2 * h), 1e-6);
    heading_derivatives(v, a + e, j, 0.01, &wp, &wdp);
    heading_derivatives(v, a - e, j, 0.01, &wm, &wdm);
    EXPECT_NEAR(dw_da[k], (wp - wm) / (2 * h), 1e-6);
    EXPECT_NEAR(dwd_da[k], (wdp - wdm) / (2 * h), 1e-6);
    heading_derivatives(v, a, j + e, 0.01, &wp, &wdp);
    heading_derivatives(v, a, j - e, 0.01, &wm, &wdm);
    EXPECT_NEAR(dwd_dj[k], (wdp - wdm) / (2 * h), 1e-6);
  }
}

}  // namespace
}  // namespace tabv::planner
