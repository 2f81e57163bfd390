// Benchmark lemniscates: limits reached, analytic derivatives against finite differences, the fitted
// trajectory against the curve, modes per lobe, and the conditions of a continuous mode change.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tabv/baseline/bench/lemniscate.hpp"

namespace tabv::baseline::bench {
namespace {

using model::Mode;
constexpr double kPi = 3.14159265358979323846;

TEST(Lemniscate, PaperLimitsAreReachedAndNotExceeded) {
  const model::VehicleParams v;
  for (const LemniscateSpec& spec : {Lemniscate2dSpec(), Lemniscate3dSpec()}) {
    const Lemniscate l(spec, v);
    // Independent sampling at 0.5 ms.
    double vmax = 0.0, amax = 0.0;
    for (double t = 0.0; t <= l.duration_s(); t += 5e-4) {
      const LemniscatePoint q = l.Evaluate(t);
      vmax = std::max(vmax, q.v.norm());
      amax = std::max(amax, q.a.norm());
    }
    EXPECT_NEAR(vmax, spec.max_speed_mps, 2e-3 * spec.max_speed_mps);
    EXPECT_NEAR(amax, spec.max_accel_mps2, 2e-3 * spec.max_accel_mps2);
    EXPECT_LE(vmax, spec.max_speed_mps * (1.0 + 1e-4));
    EXPECT_LE(amax, spec.max_accel_mps2 * (1.0 + 1e-4));
    EXPECT_NEAR(l.sampled_max_speed_mps(), vmax, 1e-3);
    EXPECT_NEAR(l.sampled_max_accel_mps2(), amax, 1e-3);
  }
}

TEST(Lemniscate, AnalyticDerivativesMatchFiniteDifferences) {
  const model::VehicleParams v;
  for (const LemniscateSpec& spec : {Lemniscate2dSpec(), Lemniscate3dSpec()}) {
    const Lemniscate l(spec, v);
    const double h = 1e-4;
    for (int i = 1; i < 200; ++i) {
      const double t = l.duration_s() * i / 200.0;
      const LemniscatePoint q = l.Evaluate(t);
      const LemniscatePoint qp = l.Evaluate(t + h), qm = l.Evaluate(t - h);
      const Eigen::Vector3d v_fd = (qp.p - qm.p) / (2 * h);
      const Eigen::Vector3d a_fd = (qp.v - qm.v) / (2 * h);
      EXPECT_LT((v_fd - q.v).norm(), 1e-6) << "t = " << t;
      EXPECT_LT((a_fd - q.a).norm(), 1e-5) << "t = " << t;
    }
  }
}

TEST(Lemniscate, StartsAndEndsAtRestAtTheCrossing) {
  const model::VehicleParams v;
  for (const LemniscateSpec& spec : {Lemniscate2dSpec(), Lemniscate3dSpec()}) {
    const Lemniscate l(spec, v);
    for (double t : {0.0, l.duration_s()}) {
      const LemniscatePoint q = l.Evaluate(t);
      EXPECT_LT((q.p - Eigen::Vector3d(0, 0, v.contact_height_m())).norm(), 1e-9);
      EXPECT_LT(q.v.norm(), 1e-12);
      EXPECT_LT(q.a.norm(), 1e-12);
    }
    EXPECT_NEAR(l.initial_heading_rad(), kPi / 4, 1e-12);
  }
}

TEST(Lemniscate, FittedTrajectoryFollowsTheCurveWithAModePerLobe) {
  const model::VehicleParams v;
  for (const LemniscateSpec& spec : {Lemniscate2dSpec(), Lemniscate3dSpec()}) {
    const Lemniscate l(spec, v);
    const auto traj = l.MakeTrajectory();
    EXPECT_NEAR(traj->duration_s(), l.duration_s(), 1e-9);
    double max_dp = 0.0, max_dv = 0.0, max_da = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      const double t = l.duration_s() * i / 4000.0;
      Eigen::Vector3d d[5];
      traj->flat_derivatives(t, d);
      const LemniscatePoint q = l.Evaluate(t);
      max_dp = std::max(max_dp, (d[0] - q.p).norm());
      max_dv = std::max(max_dv, (d[1] - q.v).norm());
      max_da = std::max(max_da, (d[2] - q.a).norm());
    }
    EXPECT_LT(max_dp, 1e-5);
    EXPECT_LT(max_dv, 1e-4);
    EXPECT_LT(max_da, 2e-3);
    for (int j = 0; j < spec.lobes; ++j) {
      const double mid = 0.5 * (l.lobe_start_s(j) + l.lobe_start_s(j + 1));
      const Mode expected = spec.aerial_odd_lobes && j % 2 == 1 ? Mode::kAerial : Mode::kTerrestrial;
      EXPECT_EQ(traj->mode_at(mid), expected) << "lobe " << j;
      EXPECT_EQ(l.lobe_is_aerial(j), expected == Mode::kAerial);
    }
  }
}

TEST(Lemniscate, ThreeDCaseHasTwoTakeoffsAndTwoLandingsAtTheCrossing) {
  const model::VehicleParams v;
  const Lemniscate l(Lemniscate3dSpec(), v);
  const auto traj = l.MakeTrajectory();
  int changes = 0;
  Mode last = traj->mode_at(0.0);
  for (size_t i = 0; i < traj->num_pieces(); ++i) {
    if (traj->pieces()[i].mode != last) {
      ++changes;
      last = traj->pieces()[i].mode;
    }
  }
  EXPECT_EQ(changes, 4);
  double peak = 0.0;
  for (double t = 0.0; t < l.duration_s(); t += 0.01) peak = std::max(peak, l.Evaluate(t).p.z());
  EXPECT_NEAR(peak, v.contact_height_m() + 1.0, 1e-3);
  for (int j = 1; j < 5; ++j) {
    const LemniscatePoint q = l.Evaluate(l.lobe_start_s(j));
    // Ground contact, no climb rate, at the crossing (x = y = 0).
    EXPECT_NEAR(q.p.z(), v.contact_height_m(), 1e-12);
    EXPECT_NEAR(q.v.z(), 0.0, 1e-9);
    EXPECT_NEAR(q.a.z(), 0.0, 1e-9);
    EXPECT_LT(q.p.head<2>().norm(), 1e-9);
  }
}

// Lateral acceleration (a . y_C, y_C the horizontal normal of the velocity) near the crossing.
double LateralAccel(const Lemniscate& l, double t) {
  const LemniscatePoint q = l.Evaluate(t);
  const Eigen::Vector2d vh = q.v.head<2>();
  const Eigen::Vector2d n(-vh.y(), vh.x());
  return q.a.head<2>().dot(n / n.norm());
}

TEST(Lemniscate, StraightenedCrossingHasNoLateralAccelerationOrItsDerivatives) {
  const model::VehicleParams v;
  const Lemniscate l3(Lemniscate3dSpec(), v);
  // Gerono with the same limits and lobes, for contrast: its lateral jerk at the crossing is not zero.
  LemniscateSpec gerono = Lemniscate3dSpec();
  gerono.crossing_straightening = 0.0;
  const Lemniscate lg(gerono, v);
  const double h = 1e-3;
  for (const Lemniscate* l : {&l3, &lg}) {
    const double tb = l->lobe_start_s(1);
    const double a0 = LateralAccel(*l, tb);
    const double jerk = (LateralAccel(*l, tb + h) - LateralAccel(*l, tb - h)) / (2 * h);
    const double snap = (LateralAccel(*l, tb + h) - 2 * a0 + LateralAccel(*l, tb - h)) / (h * h);
    EXPECT_NEAR(a0, 0.0, 1e-9);
    if (l == &l3) {
      EXPECT_LT(std::abs(jerk), 1e-4);
      EXPECT_LT(std::abs(snap), 1e-2);
    } else {
      EXPECT_GT(std::abs(jerk), 0.1);
    }
  }
}

TEST(Lemniscate, ReferenceIsContinuousAcrossEachModeChange) {
  const model::VehicleParams v;
  const Lemniscate l(Lemniscate3dSpec(), v);
  const auto traj = l.MakeTrajectory();
  for (int j = 1; j < 5; ++j) {
    const double tb = l.lobe_start_s(j);
    const model::TrajectorySample before = traj->evaluate(tb - 1e-7);
    const model::TrajectorySample after = traj->evaluate(tb + 1e-7);
    EXPECT_NE(before.mode, after.mode) << "boundary " << j;
    EXPECT_LT((before.ref.x - after.ref.x).norm(), 1e-4) << "boundary " << j;
    EXPECT_LT((before.ref.u - after.ref.u).norm(), 2e-3) << "boundary " << j;
  }
}

TEST(Lemniscate, BadSpecsNameTheField) {
  const model::VehicleParams v;
  auto expect_error = [&](LemniscateSpec s, const std::string& field) {
    try {
      const Lemniscate l(s, v);
      ADD_FAILURE() << "expected an error naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  LemniscateSpec s = Lemniscate2dSpec();
  s.max_speed_mps = 0.0;
  expect_error(s, "max_speed_mps");
  s = Lemniscate2dSpec();
  s.max_accel_mps2 = std::nan("");
  expect_error(s, "max_accel_mps2");
  s = Lemniscate2dSpec();
  s.lobes = 1;
  expect_error(s, "lobes");
  s = Lemniscate2dSpec();
  s.crossing_straightening = 2.0;
  expect_error(s, "crossing_straightening");
  s = Lemniscate2dSpec();
  s.height_m = -1.0;
  expect_error(s, "height_m");
  s = Lemniscate2dSpec();
  s.piece_s = 0.0;
  expect_error(s, "piece_s");
}

}  // namespace
}  // namespace tabv::baseline::bench
