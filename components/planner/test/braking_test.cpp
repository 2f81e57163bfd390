// The stopping trajectory: boundary values (from the trajectory's own evaluation), no motion against
// the start's direction, the limits (independent sampling), terrestrial height kept.
#include "tabv/planner/braking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace tabv::planner {
namespace {

struct BrakeRun {
  StartState start;
  BrakingResult result;
};

BrakeRun Brake(Mode mode, const Eigen::Vector3d& v, const Eigen::Vector3d& a, double heading) {
  BrakeRun r;
  r.start.mode = mode;
  r.start.p_W = Eigen::Vector3d(1.0, 2.0, mode == Mode::kTerrestrial ? model::VehicleParams().contact_height_m() : 1.5);
  r.start.v_W = v;
  r.start.a_W = a;
  r.start.heading_rad = heading;
  r.start.speed_mps = Eigen::Vector2d(std::cos(heading), std::sin(heading)).dot(v.head<2>());
  r.result = braking_trajectory(r.start, PlannerLimits(), 1.0, model::VehicleParams());
  return r;
}

// Boundary values and no motion backwards; within the limits unless `beyond_limits`.
void ExpectStops(const BrakeRun& r, bool beyond_limits = false) {
  ASSERT_TRUE(r.result.trajectory) << r.result.verify.reason;
  EXPECT_EQ(r.result.within_limits, !beyond_limits) << r.result.verify.reason;
  const model::Trajectory& traj = *r.result.trajectory;
  const double T = traj.duration_s();
  Eigen::Vector3d d[5];
  traj.flat_derivatives(0.0, d);
  EXPECT_LT((d[0] - r.start.p_W).norm(), 1e-9);
  EXPECT_LT((d[1] - r.start.v_W).norm(), 1e-9);
  EXPECT_LT((d[2] - r.start.a_W).norm(), 1e-9);
  traj.flat_derivatives(T, d);
  EXPECT_LT(d[1].norm(), 1e-9) << "at rest at the end";
  EXPECT_LT((d[0] - (r.start.p_W + 0.5 * T * r.start.v_W)).norm(), 1e-9);
  // Sampled independently of verify(): never against the start's direction, within the limits.
  const Eigen::Vector3d dir = r.start.v_W.normalized();
  const PlannerLimits limits;
  double previous = 0.0, max_speed = 0.0, max_accel = 0.0;
  for (int k = 0; k <= 400; ++k) {
    traj.flat_derivatives(T * k / 400.0, d);
    const double along = (d[0] - r.start.p_W).dot(dir);
    EXPECT_GE(along, previous - 1e-9) << "moves backwards at t = " << T * k / 400.0;
    previous = along;
    max_speed = std::max(max_speed, d[1].norm());
    max_accel = std::max(max_accel, d[2].norm());
    if (r.start.mode == Mode::kTerrestrial) {
      EXPECT_NEAR(d[0].z(), r.start.p_W.z(), 1e-12);
    }
  }
  // The acceleration is continuous: a start that still speeds up gains a little before braking
  // (measured 0.05 m/s from a0 = 1 m/s^2), bounded by a ramp-down of a0 over 0.25 s.
  EXPECT_LE(max_speed, r.start.v_W.norm() + 0.125 * r.start.a_W.norm() + 1e-9);
  if (beyond_limits) return;
  EXPECT_LE(max_speed, 1.05 * limits.max_speed_mps);
  EXPECT_LE(max_accel, 1.05 * limits.max_accel_mps2);
}

TEST(BrakingTest, TerrestrialAtFullSpeed) {
  const BrakeRun r = Brake(Mode::kTerrestrial, Eigen::Vector3d(1.5 * std::cos(0.3), 1.5 * std::sin(0.3), 0),
                           Eigen::Vector3d::Zero(), 0.3);
  ExpectStops(r);
  // A constant deceleration of a_max would stop in v^2 / (2 a_max) = 0.56 m; this one, within the
  // limit, stops at v T / 2, farther.
  const double stop_distance_m = 0.5 * r.start.v_W.norm() * r.result.duration_s;
  EXPECT_GT(stop_distance_m, 1.5 * 1.5 / (2.0 * PlannerLimits().max_accel_mps2));
  std::printf("stop from 1.5 m/s: %.2f m in %.2f s\n", stop_distance_m, r.result.duration_s);
  EXPECT_LT(stop_distance_m, 1.1);  // measured 0.84 m (1.69 m when T started at 3 v / a_max)
}

TEST(BrakingTest, TerrestrialWhileAccelerating) {
  ExpectStops(Brake(Mode::kTerrestrial, Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d(1.0, 0, 0), 0.0));
}

// Turning slowly on the ground: the heading rate a_lat / v = 3.1 rad/s of the start itself is beyond
// the limit (1.5 rad/s), so no duration keeps it; a stop is returned all the same, flagged, and
// its heading rate is at least the start's (it cannot be less at t = 0).
TEST(BrakingTest, StartBeyondALimitStillGivesAStop) {
  const BrakeRun r = Brake(Mode::kTerrestrial, Eigen::Vector3d(0.26, 0, 0), Eigen::Vector3d(0, 0.8, 0), 0.0);
  ExpectStops(r, true);
  EXPECT_FALSE(r.result.verify.reason.empty());
  EXPECT_GE(r.result.verify.max_heading_rate_radps, 0.8 / 0.26 - 1e-6);
  // No stop can have a heading rate below the start's own, 2.05x the limit. The returned one's
  // worst ratio is 3.58 (its heading acceleration); which duration is least beyond the limits is
  // not checked independently here.
  const double inherited = 0.8 / 0.26 / PlannerLimits().max_heading_rate_radps;
  EXPECT_GE(r.result.worst_limit_ratio, inherited - 1e-6);
  EXPECT_LT(r.result.worst_limit_ratio, 2.0 * 3.58);
  EXPECT_LE(r.result.duration_s, 0.5 * std::pow(1.2, 9) + 1e-9);  // one of the durations tried
}

TEST(BrakingTest, Aerial) {
  ExpectStops(Brake(Mode::kAerial, Eigen::Vector3d(1.2, 0.5, 0.3), Eigen::Vector3d(0.3, 0.0, -0.2), 0.4));
}

}  // namespace
}  // namespace tabv::planner
