// Front end alone: primitives, reversing, the flight energy cost, collision clearance, time budget.
#include <cmath>

#include <gtest/gtest.h>

#include "tabv/planner/kinodynamic_search.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

SearchParams NoTimeBudget() {
  SearchParams p;
  p.max_time_s = 600.0;
  return p;
}

StartState Start(double x, double y, double heading) {
  StartState s;
  s.p_W = Eigen::Vector3d(x, y, 0);
  s.heading_rad = heading;
  return s;
}

Goal GroundGoal(double x, double y, double heading) {
  Goal g;
  g.p_W = Eigen::Vector3d(x, y, 0);
  g.heading_rad = heading;
  return g;
}

int CountAerial(const SearchSummary& s) {
  int n = 0;
  for (const PathPoint& p : s.path) n += p.piece_mode == Mode::kAerial ? 1 : 0;
  return n;
}

TEST(SearchTest, DrivesStraightInTheOpen) {
  const PrimitiveField world = open_world();
  const KinodynamicSearch search(NoTimeBudget(), PlannerLimits(), model::VehicleParams());
  const SearchSummary s = search.Search(Start(-4, 0, 0), GroundGoal(4, 0, 0), &world);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(CountAerial(s), 0);
  EXPECT_GT(s.expanded_nodes, 0);
  EXPECT_NEAR(s.path.back().p_W.x(), 4.0, SearchParams().goal_tolerance_m);
  EXPECT_LT(s.length_m, 8.0 + 1.0);
  for (const PathPoint& p : s.path) {
    EXPECT_NEAR(p.p_W.z(), search.ground_body_height_m(), 1e-12);
    EXPECT_EQ(p.direction, 1);
    // The unicycle state's velocity is along its heading (no lateral motion, eq. 15).
    EXPECT_NEAR(p.v_W.y() * std::cos(p.heading_rad) - p.v_W.x() * std::sin(p.heading_rad), 0.0, 1e-12);
  }
}

TEST(SearchTest, ReversesOnlyWhenAllowed) {
  const PrimitiveField world = open_world();
  PlannerLimits limits;
  const KinodynamicSearch forward_only(NoTimeBudget(), limits, model::VehicleParams());
  const SearchSummary f = forward_only.Search(Start(0, 0, 0), GroundGoal(-3, 0, 0), &world);
  ASSERT_TRUE(f.ok()) << f.message;
  for (const PathPoint& p : f.path) EXPECT_EQ(p.direction, 1);
  limits.allow_reverse = true;
  const KinodynamicSearch reversing(NoTimeBudget(), limits, model::VehicleParams());
  const SearchSummary r = reversing.Search(Start(0, 0, 0), GroundGoal(-3, 0, 0), &world);
  ASSERT_TRUE(r.ok()) << r.message;
  bool backwards = false;
  for (const PathPoint& p : r.path) {
    if (p.direction == -1) {
      backwards = true;
      EXPECT_LE(p.speed_mps, 0.0);
    }
  }
  EXPECT_TRUE(backwards);
  EXPECT_LT(r.cost, f.cost);  // straight back is cheaper than a loop
}

// The energy cost is what makes it drive: without it, the low wall is flown over.
TEST(SearchTest, FlightEnergyCostMakesItDriveAroundALowWall) {
  const PrimitiveField world = low_wall_world();
  const KinodynamicSearch with_cost(NoTimeBudget(), PlannerLimits(), model::VehicleParams());
  const SearchSummary a = with_cost.Search(Start(0, 0, 0), GroundGoal(8, 0, 0), &world);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_EQ(CountAerial(a), 0);
  EXPECT_EQ(a.flight_time_s, 0.0);

  SearchParams free_flight = NoTimeBudget();
  free_flight.aerial_cost_per_s = 0.0;
  free_flight.takeoff_cost_s = 0.0;
  // An aerial goal above the far side makes flying straight over the wall the shortest way.
  Goal above;
  above.p_W = Eigen::Vector3d(8, 0, 1.7);
  above.mode = GoalMode::kAerial;
  const KinodynamicSearch no_cost(free_flight, PlannerLimits(), model::VehicleParams());
  const SearchSummary b = no_cost.Search(Start(0, 0, 0), above, &world);
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_GT(CountAerial(b), 0);
  EXPECT_GT(b.flight_time_s, 0.0);
}

// The fence forces a takeoff and a landing; every path point keeps the safety distance.
TEST(SearchTest, FenceGivesTakeoffAndLanding) {
  const PrimitiveField world = fence_world();
  const PlannerLimits limits;
  const KinodynamicSearch search(NoTimeBudget(), limits, model::VehicleParams());
  const SearchSummary s = search.Search(Start(0, 0, 0), GroundGoal(10, 0, 0), &world);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_GT(s.flight_time_s, 0.0);
  EXPECT_EQ(s.path.back().mode, Mode::kTerrestrial);
  int takeoffs = 0, landings = 0;
  for (std::size_t k = 1; k < s.path.size(); ++k) {
    takeoffs += s.path[k - 1].mode == Mode::kTerrestrial && s.path[k].mode == Mode::kAerial;
    landings += s.path[k - 1].mode == Mode::kAerial && s.path[k].mode == Mode::kTerrestrial;
    if (k > 1) {
      EXPECT_GE(world.distance(s.path[k].p_W), limits.safety_distance_m);
    }
  }
  EXPECT_EQ(takeoffs, 1);
  EXPECT_EQ(landings, 1);
}

TEST(SearchTest, TerrestrialGoalHeadingIsMet) {
  const PrimitiveField world = open_world();
  const KinodynamicSearch search(NoTimeBudget(), PlannerLimits(), model::VehicleParams());
  const SearchSummary s = search.Search(Start(0, 0, 0), GroundGoal(3, 3, kPi / 2), &world);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_LE(std::abs(std::remainder(s.path.back().heading_rad - kPi / 2, 2 * kPi)),
            SearchParams().goal_heading_tolerance_rad);
}

// The time budget uses the clock passed in: a clock that jumps 1 s per call stops the search.
TEST(SearchTest, TimeBudgetUsesTheGivenClock) {
  const PrimitiveField world = fence_world();
  double now = 0.0;
  SearchParams params;
  params.max_time_s = 0.5;
  const KinodynamicSearch search(params, PlannerLimits(), model::VehicleParams(), [&now] { return now += 1.0; });
  const SearchSummary s = search.Search(Start(0, 0, 0), GroundGoal(10, 0, 0), &world);
  EXPECT_EQ(s.status, SearchStatus::kTimeLimit);
  EXPECT_TRUE(s.path.empty());
}

TEST(SearchTest, ExpansionLimit) {
  const PrimitiveField world = fence_world();
  SearchParams params = NoTimeBudget();
  params.max_expansions = 10;
  const KinodynamicSearch search(params, PlannerLimits(), model::VehicleParams());
  const SearchSummary s = search.Search(Start(0, 0, 0), GroundGoal(10, 0, 0), &world);
  EXPECT_EQ(s.status, SearchStatus::kExpansionLimit);
  EXPECT_EQ(s.expanded_nodes, 10);
}

}  // namespace
}  // namespace tabv::planner
