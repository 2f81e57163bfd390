// The previous planner's back end (RA-L 2022 style): the curvature against the closed form of a
// circle, its penalty's gradient against central finite differences (per sample and through MINCO
// with respect to q and T), no heading terms in its cost, and a plan in an open world that passes
// the planner's verification.
#include <cmath>

#include <gtest/gtest.h>

#include "tabv/baseline/previous_planner.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::baseline {
namespace {

using Vec3 = Eigen::Vector3d;
using planner::Mode;

TEST(PreviousPlanner, CurvatureOfACircleIsOneOverTheRadius) {
  // p = R (cos wt, sin wt): v = R w (-sin, cos), a = -R w^2 (cos, sin); kappa = 1 / R at any speed.
  for (double R : {0.5, 2.0, 7.0}) {
    for (double w : {0.3, 1.7}) {
      const double th = 0.4;
      const Vec3 v(-R * w * std::sin(th), R * w * std::cos(th), 0.3);  // z is ignored
      const Vec3 a(-R * w * w * std::cos(th), -R * w * w * std::sin(th), -2.0);
      EXPECT_NEAR(horizontal_curvature(v, a), 1.0 / R, 1e-12) << "R " << R << " w " << w;
    }
  }
  EXPECT_EQ(horizontal_curvature(Vec3(1.0, 0.0, 0.0), Vec3(3.0, 0.0, 0.0)), 0.0);  // straight
}

TEST(PreviousPlanner, CurvaturePenaltyGradientMatchesFiniteDifferences) {
  PreviousPlannerParams params;
  params.min_curvature_speed_mps = 0.3;  // samples inside the fade too
  const CurvaturePenalty pen(params);
  const Vec3 zero = Vec3::Zero();
  int active = 0;
  for (const auto& [v, a] :
       {std::pair{Vec3(0.45, 0.1, 0.0), Vec3(0.2, 0.9, 0.1)},  // in the fade
        std::pair{Vec3(1.2, -0.4, 0.0), Vec3(-1.0, -1.5, 0.0)}, std::pair{Vec3(-0.3, 1.5, 0.2), Vec3(2.0, 0.3, 0.0)}}) {
    Vec3 gp = zero, gv = zero, ga = zero, gj = zero;
    const double value = pen.evaluate(Mode::kTerrestrial, zero, v, a, zero, &gp, &gv, &ga, &gj);
    ASSERT_GT(value, 0.0) << "the penalty must be active for the check to mean anything";
    ++active;
    EXPECT_EQ(gp, zero);
    EXPECT_EQ(gj, zero);
    auto f = [&](const Vec3& vv, const Vec3& aa) {
      Vec3 t0 = zero, t1 = zero, t2 = zero, t3 = zero;
      return pen.evaluate(Mode::kTerrestrial, zero, vv, aa, zero, &t0, &t1, &t2, &t3);
    };
    const double h = 1e-7;
    for (int d = 0; d < 3; ++d) {
      const Vec3 e = Vec3::Unit(d) * h;
      const double fd_v = (f(v + e, a) - f(v - e, a)) / (2 * h);
      const double fd_a = (f(v, a + e) - f(v, a - e)) / (2 * h);
      EXPECT_NEAR(gv[d], fd_v, 1e-5 * (1.0 + std::abs(fd_v))) << "d/dv_" << d;
      EXPECT_NEAR(ga[d], fd_a, 1e-5 * (1.0 + std::abs(fd_a))) << "d/da_" << d;
    }
    // Aerial pieces carry no curvature term.
    Vec3 g0 = zero, g1 = zero, g2 = zero, g3 = zero;
    EXPECT_EQ(pen.evaluate(Mode::kAerial, zero, v, a, zero, &g0, &g1, &g2, &g3), 0.0);
    EXPECT_EQ(g1, zero);
  }
  EXPECT_EQ(active, 3);
}

// A wiggly terrestrial-aerial MINCO problem on which the curvature limit is active.
planner::RefinerProblem WigglyProblem() {
  planner::RefinerProblem pb;
  const int m = 5;
  pb.head = planner::Pva::Zero();
  pb.head.col(0) = Vec3(0.0, 0.0, 0.12);
  pb.head.col(1) = Vec3(0.6, 0.0, 0.0);
  pb.tail = planner::Pva::Zero();
  pb.tail.col(0) = Vec3(5.0, 0.5, 0.12);
  pb.waypoints.resize(3, m - 1);
  pb.waypoints << 1.0, 2.0, 3.1, 4.0,  //
      0.7, -0.6, 0.8, -0.3,            //
      0.12, 0.6, 0.5, 0.12;
  pb.durations = (Eigen::VectorXd(m) << 1.1, 0.9, 1.0, 1.2, 0.8).finished();
  pb.modes = {Mode::kTerrestrial, Mode::kAerial, Mode::kAerial, Mode::kTerrestrial, Mode::kTerrestrial};
  pb.directions = std::vector<int>(m, 1);
  return pb;
}

TEST(PreviousPlanner, CurvatureCostGradientThroughMincoMatchesFiniteDifferences) {
  const planner::RefinerProblem pb = WigglyProblem();
  const planner::PrimitiveField field = planner::open_world();
  PreviousPlannerParams params;
  const CurvaturePenalty pen(params);
  planner::CostMask none;
  none.time = none.state = none.collision = none.nonholonomic = none.energy = false;
  planner::TrajectoryCost cost(planner::RefinerOptions(), planner::PlannerLimits(), 0.12, &field, pb, none, &pen);
  Eigen::Matrix3Xd gq;
  Eigen::VectorXd gT;
  planner::CostTerms terms;
  const double value = cost.evaluate(pb.waypoints, pb.durations, &gq, &gT, &terms);
  ASSERT_GT(terms.extra, 0.0);
  EXPECT_DOUBLE_EQ(value, terms.extra);
  const double h = 1e-6;
  for (int i = 0; i < gq.cols(); ++i) {
    for (int d = 0; d < 3; ++d) {
      Eigen::Matrix3Xd qp = pb.waypoints, qm = pb.waypoints;
      qp(d, i) += h;
      qm(d, i) -= h;
      const double fd =
          (cost.evaluate(qp, pb.durations, nullptr, nullptr) - cost.evaluate(qm, pb.durations, nullptr, nullptr)) /
          (2 * h);
      EXPECT_NEAR(gq(d, i), fd, 1e-4 * (1.0 + std::abs(fd))) << "dK/dq(" << d << ", " << i << ")";
    }
  }
  for (int i = 0; i < gT.size(); ++i) {
    Eigen::VectorXd Tp = pb.durations, Tm = pb.durations;
    Tp[i] += h;
    Tm[i] -= h;
    const double fd =
        (cost.evaluate(pb.waypoints, Tp, nullptr, nullptr) - cost.evaluate(pb.waypoints, Tm, nullptr, nullptr)) /
        (2 * h);
    EXPECT_NEAR(gT[i], fd, 1e-4 * (1.0 + std::abs(fd))) << "dK/dT(" << i << ")";
  }
}

TEST(PreviousPlanner, CostCarriesNoHeadingTerms) {
  const planner::RefinerProblem pb = WigglyProblem();
  const planner::PrimitiveField field = planner::open_world();
  const planner::CostVariant variant = previous_cost(PreviousPlannerParams());
  EXPECT_FALSE(variant.mask.nonholonomic);
  planner::PlannerLimits tight, loose;
  tight.max_heading_rate_radps = 0.05;  // every terrestrial sample above these when J_n is on
  tight.max_heading_accel_radps2 = 0.05;
  loose.max_heading_rate_radps = 10.0;
  loose.max_heading_accel_radps2 = 50.0;
  planner::CostTerms t_tight, t_loose, t_paper;
  planner::TrajectoryCost c_tight(planner::RefinerOptions(), tight, 0.12, &field, pb, variant.mask,
                                  variant.extra.get());
  planner::TrajectoryCost c_loose(planner::RefinerOptions(), loose, 0.12, &field, pb, variant.mask,
                                  variant.extra.get());
  planner::TrajectoryCost c_paper(planner::RefinerOptions(), tight, 0.12, &field, pb);
  const double k_tight = c_tight.evaluate(pb.waypoints, pb.durations, nullptr, nullptr, &t_tight);
  const double k_loose = c_loose.evaluate(pb.waypoints, pb.durations, nullptr, nullptr, &t_loose);
  c_paper.evaluate(pb.waypoints, pb.durations, nullptr, nullptr, &t_paper);
  EXPECT_GT(t_paper.nonholonomic, 0.0);  // the paper's cost sees these heading limits ...
  EXPECT_EQ(t_tight.nonholonomic, 0.0);  // ... the previous planner's does not
  EXPECT_EQ(k_tight, k_loose);
  EXPECT_GT(t_tight.extra, 0.0);
  EXPECT_EQ(t_paper.extra, 0.0);
  // The RA-L boundary states: zero acceleration at rest ends unless aligned.
  EXPECT_EQ(previous_refiner_options(planner::RefinerOptions(), PreviousPlannerParams()).rest_accel_mps2, 0.0);
  PreviousPlannerParams aligned;
  aligned.align_end_headings = true;
  EXPECT_EQ(previous_refiner_options(planner::RefinerOptions(), aligned).rest_accel_mps2,
            planner::RefinerOptions().rest_accel_mps2);
}

TEST(PreviousPlanner, InvalidParamsNameTheField) {
  PreviousPlannerParams p;
  p.max_curvature_per_m = -1.0;
  try {
    CurvaturePenalty pen(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_curvature_per_m"), std::string::npos) << e.what();
  }
}

TEST(PreviousPlanner, PlansAStraightDriveThatPassesVerification) {
  const model::VehicleParams vehicle;
  const planner::Planner planner =
      make_previous_planner(planner::PlannerLimits(), planner::SearchParams(), planner::RefinerOptions(),
                            planner::VerifyParams(), planner::RetryParams(), vehicle, PreviousPlannerParams());
  const planner::PrimitiveField field = planner::open_world();
  planner::StartState start;
  start.p_W = Vec3(-4.0, 0.0, 0.0);
  planner::Goal goal;
  goal.p_W = Vec3(3.5, 1.0, 0.0);
  goal.heading_rad = 0.0;
  const planner::PlanResult r = planner.Plan(start, goal, &field);
  ASSERT_TRUE(r.ok()) << planner::ToString(r.status) << ": " << r.message;
  EXPECT_EQ(r.refine.final.nonholonomic, 0.0);
  EXPECT_LE(r.verify.max_heading_rate_radps, 1.05 * planner::PlannerLimits().max_heading_rate_radps);
  Eigen::Vector3d d[5];
  r.trajectory->flat_derivatives(r.trajectory->duration_s(), d);
  EXPECT_NEAR(d[0].x(), 3.5, 1e-6);
  EXPECT_NEAR(d[0].y(), 1.0, 1e-6);
}

}  // namespace
}  // namespace tabv::baseline
