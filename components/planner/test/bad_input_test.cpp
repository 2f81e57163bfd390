// Bad input gives a clear status and no trajectory, never a crash (issue 12).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tabv/planner/planner.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class BadInputTest : public ::testing::Test {
 protected:
  BadInputTest()
      : planner_(PlannerLimits(), SearchParams(), RefinerOptions(), VerifyParams(), RetryParams(),
                 model::VehicleParams()),
        world_(low_wall_world()) {
    start_.p_W = Eigen::Vector3d(0, 0, 0);
    goal_.p_W = Eigen::Vector3d(8, 0, 0);
  }
  void Expect(const PlanResult& r, PlanStatus status, SearchStatus search_status) {
    EXPECT_EQ(r.status, status) << r.message;
    EXPECT_EQ(r.search.status, search_status) << r.message;
    EXPECT_EQ(r.trajectory, nullptr);
    EXPECT_FALSE(r.message.empty());
  }
  Planner planner_;
  PrimitiveField world_;
  StartState start_;
  Goal goal_;
};

TEST_F(BadInputTest, GoalInsideObstacle) {
  goal_.p_W = Eigen::Vector3d(4.15, 0, 0);  // inside the wall
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kGoalInCollision);
}

TEST_F(BadInputTest, GoalOutsideMap) {
  goal_.p_W = Eigen::Vector3d(30, 0, 0);
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kGoalOutsideMap);
  goal_.p_W = Eigen::Vector3d(8, 0, 50);  // aerial goal above the flight band
  goal_.mode = GoalMode::kAerial;
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kGoalOutsideMap);
}

TEST_F(BadInputTest, StartInCollision) {
  start_.p_W = Eigen::Vector3d(3.9, 0, 0);  // 0.1 m from the wall, radius 0.35 m
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kStartInCollision);
}

TEST_F(BadInputTest, StartOutsideMap) {
  start_.p_W = Eigen::Vector3d(-20, 0, 0);
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kStartOutsideMap);
}

TEST_F(BadInputTest, NanGoalHeading) {
  goal_.heading_rad = kNaN;
  Expect(planner_.Plan(start_, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kInvalidGoal);
}

TEST_F(BadInputTest, NanStartOrGoalPosition) {
  StartState s = start_;
  s.heading_rad = kNaN;
  Expect(planner_.Plan(s, goal_, &world_), PlanStatus::kInvalidInput, SearchStatus::kInvalidStart);
  Goal g = goal_;
  g.p_W.x() = kNaN;
  Expect(planner_.Plan(start_, g, &world_), PlanStatus::kInvalidInput, SearchStatus::kInvalidGoal);
}

TEST_F(BadInputTest, EmptyMap) {
  const PrimitiveField empty{Eigen::AlignedBox3d()};  // default box is empty
  Expect(planner_.Plan(start_, goal_, &empty), PlanStatus::kInvalidInput, SearchStatus::kEmptyMap);
  Expect(planner_.Plan(start_, goal_, nullptr), PlanStatus::kInvalidInput, SearchStatus::kEmptyMap);
}

// A goal walled in on all sides (tall walls): no path, reported as such.
TEST_F(BadInputTest, UnreachableGoal) {
  PrimitiveField world = open_world();
  world.add_box({Eigen::Vector3d(2, -2, 0), Eigen::Vector3d(2.2, 2, 10)});
  world.add_box({Eigen::Vector3d(5.8, -2, 0), Eigen::Vector3d(6, 2, 10)});
  world.add_box({Eigen::Vector3d(2, -2.2, 0), Eigen::Vector3d(6, -2, 10)});
  world.add_box({Eigen::Vector3d(2, 2, 0), Eigen::Vector3d(6, 2.2, 10)});
  goal_.p_W = Eigen::Vector3d(4, 0, 0);
  SearchParams search;
  search.max_expansions = 20000;
  search.max_time_s = 600.0;
  const Planner planner(PlannerLimits(), search, RefinerOptions(), VerifyParams(), RetryParams(),
                        model::VehicleParams());
  const PlanResult r = planner.Plan(start_, goal_, &world);
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_TRUE(r.search.status == SearchStatus::kNoPath || r.search.status == SearchStatus::kExpansionLimit);
  EXPECT_EQ(r.trajectory, nullptr);
}

TEST_F(BadInputTest, StartAtGoal) {
  goal_.p_W = start_.p_W;
  const PlanResult r = planner_.Plan(start_, goal_, &world_);
  EXPECT_EQ(r.status, PlanStatus::kAtGoal) << r.message;
  EXPECT_EQ(r.trajectory, nullptr);
}

TEST(ParamsTest, InvalidParamsAreRejectedWithTheFieldName) {
  std::string error;
  PlannerLimits limits;
  limits.max_speed_mps = -1.0;
  EXPECT_FALSE(limits.IsValid(&error));
  EXPECT_NE(error.find("max_speed_mps"), std::string::npos) << error;
  SearchParams search;
  search.accel_levels = 4;
  EXPECT_FALSE(search.IsValid(&error));
  EXPECT_NE(error.find("accel_levels"), std::string::npos) << error;
  RefinerOptions options;
  options.samples_per_piece = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("samples_per_piece"), std::string::npos) << error;
  EXPECT_THROW(MincoRefiner(options, PlannerLimits(), model::VehicleParams()), std::invalid_argument);
  EXPECT_TRUE(PlannerLimits().IsValid(&error));
  EXPECT_TRUE(SearchParams().IsValid(&error));
  EXPECT_TRUE(RefinerOptions().IsValid(&error));
  EXPECT_TRUE(VerifyParams().IsValid(&error));
}

}  // namespace
}  // namespace tabv::planner
