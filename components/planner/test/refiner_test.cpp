// The Ceres refinement on its own: limits restored from a too-fast guess, an obstacle pushed out of.
#include <cmath>

#include <gtest/gtest.h>

#include "tabv/planner/minco_refiner.hpp"
#include "tabv/planner/scenarios.hpp"
#include "tabv/planner/verify.hpp"

namespace tabv::planner {
namespace {

constexpr double kGroundZ = 0.12;

RefinerOptions NoTimeBudget() {
  RefinerOptions o;
  o.max_solver_time_s = 600.0;
  return o;
}

// Straight aerial line with durations far too short (5 m/s on a 2 m/s vehicle).
RefinerProblem StraightLine(int pieces, double length, double duration) {
  RefinerProblem pb;
  pb.head.col(0) = Eigen::Vector3d(-length / 2, 0, 1.5);
  pb.tail.col(0) = Eigen::Vector3d(length / 2, 0, 1.5);
  pb.waypoints.resize(3, pieces - 1);
  for (int i = 0; i < pieces - 1; ++i) {
    pb.waypoints.col(i) = Eigen::Vector3d(-length / 2 + length * (i + 1) / pieces, 0, 1.5);
  }
  pb.durations = Eigen::VectorXd::Constant(pieces, duration / pieces);
  pb.modes.assign(static_cast<std::size_t>(pieces), Mode::kAerial);
  pb.directions.assign(static_cast<std::size_t>(pieces), 1);
  return pb;
}

TEST(RefinerTest, RestoresSpeedAndAccelerationLimits) {
  const PrimitiveField world = open_world();
  const PlannerLimits limits;
  const MincoRefiner refiner(NoTimeBudget(), limits, model::VehicleParams());
  RefinerResult result;
  RefinerSummary summary;
  refiner.Refine(StraightLine(6, 8.0, 1.6), world, &result, &summary);
  ASSERT_NE(summary.status, RefinerStatus::kInvalidInput) << summary.message;
  EXPECT_NE(summary.status, RefinerStatus::kFailure) << summary.BriefReport();
  EXPECT_LT(summary.final.total, summary.initial.total);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_GT(summary.cost_evaluations, summary.iterations);
  const model::Trajectory traj(result.pieces, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const VerifyReport r = verify(traj, world, limits, kGroundZ);
  EXPECT_TRUE(r.ok) << r.reason << " | " << summary.BriefReport();
  // 8 m at a_max = 2 and v_max = 2 (0.85 x in the penalties) needs at least 8 / 2 + 2 / 2 = 5 s.
  EXPECT_GT(traj.duration_s(), 5.0);
  EXPECT_LT(traj.duration_s(), 3.0 * 5.0);
}

TEST(RefinerTest, PushesTheTrajectoryOutOfAnObstacle) {
  PrimitiveField world = open_world();
  world.add_cylinder({Eigen::Vector2d(0.0, 0.1), 0.4, 0.0, 3.0});
  const PlannerLimits limits;
  const MincoRefiner refiner(NoTimeBudget(), limits, model::VehicleParams());
  RefinerResult result;
  RefinerSummary summary;
  refiner.Refine(StraightLine(8, 8.0, 8.0), world, &result, &summary);
  EXPECT_GT(summary.initial.collision, 0.0);
  EXPECT_LT(summary.final.collision, 1e-2 * summary.initial.collision) << summary.BriefReport();
  const model::Trajectory traj(result.pieces, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const VerifyReport r = verify(traj, world, limits, kGroundZ);
  EXPECT_GT(r.min_clearance_m, limits.vehicle_radius_m) << summary.BriefReport();
}

TEST(RefinerTest, InvalidProblems) {
  const PrimitiveField world = open_world();
  const MincoRefiner refiner(NoTimeBudget(), PlannerLimits(), model::VehicleParams());
  RefinerResult result;
  RefinerSummary summary;
  RefinerProblem pb = StraightLine(3, 4.0, 4.0);
  pb.durations[1] = -1.0;
  refiner.Refine(pb, world, &result, &summary);
  EXPECT_EQ(summary.status, RefinerStatus::kInvalidInput);
  pb = StraightLine(3, 4.0, 4.0);
  pb.modes.pop_back();
  refiner.Refine(pb, world, &result, &summary);
  EXPECT_EQ(summary.status, RefinerStatus::kInvalidInput);
  pb = StraightLine(3, 4.0, 4.0);
  pb.waypoints(0, 0) = std::nan("");
  refiner.Refine(pb, world, &result, &summary);
  EXPECT_EQ(summary.status, RefinerStatus::kInvalidInput);
  EXPECT_FALSE(summary.message.empty());
}

}  // namespace
}  // namespace tabv::planner
