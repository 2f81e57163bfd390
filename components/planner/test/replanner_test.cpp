// When the planner component replans and from where (Replanner), on a straight aerial trajectory
// along x at 1 m/s and analytic obstacles beside it.
#include "tabv/planner/replanner.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/distance_field.hpp"

namespace tabv::planner {
namespace {

constexpr double kRadius = 0.35;

std::shared_ptr<const model::Trajectory> StraightLine() {
  model::TrajectoryPiece piece;
  piece.duration_s = 10.0;
  piece.mode = model::Mode::kAerial;
  piece.coeffs[0] = Eigen::Vector3d(0.0, 0.0, 1.0);
  piece.coeffs[1] = Eigen::Vector3d(1.0, 0.0, 0.0);  // 1 m/s along x
  return std::make_shared<const model::Trajectory>(std::vector<model::TrajectoryPiece>{piece},
                                                   model::YawPolicy::kConstant, 0.0, model::VehicleParams());
}

// A box beside the line at x in [5, 6], its near face `gap_m` from the line (y = gap_m).
PrimitiveField BoxBeside(double gap_m) {
  PrimitiveField f(Eigen::AlignedBox3d(Eigen::Vector3d(-2, -5, 0), Eigen::Vector3d(15, 5, 3)));
  f.add_box({Eigen::Vector3d(5, gap_m, 0), Eigen::Vector3d(6, gap_m + 1, 3)});
  return f;
}

Replanner Tracking(const ReplanParams& params) {
  Replanner r(params, kRadius);
  Goal goal;
  goal.p_W = Eigen::Vector3d(10, 0, 1);
  goal.mode = GoalMode::kAerial;
  r.set_goal(goal, 1);
  r.set_trajectory(StraightLine(), 0.0, 0.0);
  return r;
}

TEST(ReplannerTest, NewGoalThenPeriod) {
  Replanner r(ReplanParams(), kRadius);
  EXPECT_EQ(r.should_replan(0.0, Eigen::Vector3d::Zero(), nullptr), ReplanReason::kNone);  // no goal
  Goal goal;
  goal.p_W = Eigen::Vector3d(10, 0, 1);
  r.set_goal(goal, 1);
  EXPECT_EQ(r.should_replan(0.0, Eigen::Vector3d::Zero(), nullptr), ReplanReason::kNewGoal);
  r.set_trajectory(StraightLine(), 0.0, 0.0);
  EXPECT_EQ(r.should_replan(1.9, Eigen::Vector3d(1.9, 0, 1), nullptr), ReplanReason::kNone);
  EXPECT_EQ(r.should_replan(2.0, Eigen::Vector3d(2.0, 0, 1), nullptr), ReplanReason::kPeriod);
  r.set_goal(goal, 1);  // the same goal again: nothing new
  EXPECT_EQ(r.should_replan(1.0, Eigen::Vector3d(1.0, 0, 1), nullptr), ReplanReason::kNone);
  r.set_goal(goal, 2);
  EXPECT_EQ(r.should_replan(1.0, Eigen::Vector3d(1.0, 0, 1), nullptr), ReplanReason::kNewGoal);
}

TEST(ReplannerTest, FailedPlanIsRetriedAfterTheInterval) {
  Replanner r = Tracking(ReplanParams());
  r.plan_failed(3.0);
  EXPECT_EQ(r.should_replan(3.5, Eigen::Vector3d(3.5, 0, 1), nullptr), ReplanReason::kNone);
  EXPECT_EQ(r.should_replan(4.0, Eigen::Vector3d(4.0, 0, 1), nullptr), ReplanReason::kRetry);
}

TEST(ReplannerTest, CollisionAheadUsesTheRadiusPlusTheMargin) {
  ReplanParams params;
  params.collision_check_margin_m = 0.1;
  const Replanner r = Tracking(params);
  // At t = 1 s the box (4 m ahead) is within the 4 s horizon.
  const Eigen::Vector3d p(1, 0, 1);
  const PrimitiveField touching = BoxBeside(0.3), grazing = BoxBeside(0.4), clear = BoxBeside(0.5);
  EXPECT_EQ(r.should_replan(1.0, p, &touching), ReplanReason::kCollisionAhead);
  EXPECT_EQ(r.should_replan(1.0, p, &grazing), ReplanReason::kCollisionAhead);  // 0.40 < 0.35 + 0.1
  EXPECT_EQ(r.should_replan(1.0, p, &clear), ReplanReason::kNone);
  // Beyond the horizon (box at 5 m, horizon 4 s from t = 0.5 s at 1 m/s): not yet.
  EXPECT_EQ(r.should_replan(0.5, Eigen::Vector3d(0.5, 0, 1), &touching), ReplanReason::kNone);
  // Without the margin the grazing box is accepted.
  params.collision_check_margin_m = 0.0;
  EXPECT_EQ(Tracking(params).should_replan(1.0, p, &grazing), ReplanReason::kNone);
}

TEST(ReplannerTest, NewPlansStartOnTheReferenceAhead) {
  const Replanner r = Tracking(ReplanParams());
  double start_time_s = 0.0;
  const StartState s = r.start_state(2.0, Eigen::Vector3d(1.9, 0.05, 1), 0.0, model::Mode::kAerial, &start_time_s);
  EXPECT_DOUBLE_EQ(start_time_s, 2.0 + ReplanParams().lookahead_s);
  EXPECT_NEAR(s.p_W.x(), start_time_s, 1e-12);  // on the reference, not at the odometry
  EXPECT_NEAR(s.p_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.v_W.x(), 1.0, 1e-12);
  EXPECT_EQ(s.mode, model::Mode::kAerial);
}

TEST(ReplannerTest, WindowIsClippedToTheGeofence) {
  ReplanParams params;
  params.window_margin_m = 4.0;
  const Eigen::Vector3d start(-8, 0, 0), goal(8, 1, 0);
  const Eigen::AlignedBox3d open = Replanner(params, kRadius).window(start, goal, 0.0, 3.0);
  EXPECT_TRUE(open.min().isApprox(Eigen::Vector3d(-12, -4, 0)));
  EXPECT_TRUE(open.max().isApprox(Eigen::Vector3d(12, 5, 3)));
  params.geofence.min_xy_m = Eigen::Vector2d(-10, -3);
  params.geofence.max_xy_m = Eigen::Vector2d(10, 3);
  const Replanner fenced(params, kRadius);
  const Eigen::AlignedBox3d box = fenced.window(start, goal, 0.0, 3.0);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-10, -3, 0))) << box.min().transpose();
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(10, 3, 3))) << box.max().transpose();
  // A start pushed out of the fence in y keeps window_margin_m around it in y, to plan back in;
  // x stays clipped.
  const Eigen::AlignedBox3d out = fenced.window(Eigen::Vector3d(-8, -3.5, 0), goal, 0.0, 3.0);
  EXPECT_TRUE(out.min().isApprox(Eigen::Vector3d(-10, -7.5, 0))) << out.min().transpose();
  EXPECT_TRUE(out.max().isApprox(Eigen::Vector3d(10, 3, 3))) << out.max().transpose();
  EXPECT_TRUE(params.geofence.contains(Eigen::Vector3d(10, -3, 5)));
  EXPECT_FALSE(params.geofence.contains(Eigen::Vector3d(10.01, 0, 0)));
  EXPECT_TRUE(Geofence().contains(Eigen::Vector3d(1e6, -1e6, 0)));  // no fence
}

TEST(ReplannerTest, GeofenceNeedsBothCornersInOrder) {
  ReplanParams params;
  params.geofence.min_xy_m = Eigen::Vector2d(-1, -1);
  try {
    Replanner(params, kRadius);
    FAIL() << "one corner accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("geofence.max_xy_m"), std::string::npos) << e.what();
  }
  params.geofence.max_xy_m = Eigen::Vector2d(1, -2);
  try {
    Replanner(params, kRadius);
    FAIL() << "max below min accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must be above min_xy_m"), std::string::npos) << e.what();
  }
  params.geofence.max_xy_m = Eigen::Vector2d(1, 1);
  EXPECT_NO_THROW(Replanner(params, kRadius));
}

}  // namespace
}  // namespace tabv::planner
