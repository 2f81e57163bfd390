// Seeded random forests with a fence: the planner never crashes, every outcome has a status, and every
// accepted trajectory passes an independent re-check on the world (clearance, ground height, limits).
#include <iostream>

#include <gtest/gtest.h>

#include "tabv/planner/planner.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

TEST(RandomWorldTest, ForestsWithAFence) {
  SearchParams search;
  search.max_time_s = 600.0;  // no time budgets in tests: expansions bound the search
  RefinerOptions refiner;
  refiner.max_solver_time_s = 600.0;
  const PlannerLimits limits;
  const Planner planner(limits, search, refiner, VerifyParams(), RetryParams(), model::VehicleParams());
  int success = 0;
  const int trials = 10;
  for (unsigned seed = 1; seed <= trials; ++seed) {
    const PrimitiveField world = random_forest_world(seed);
    StartState start;
    start.p_W = Eigen::Vector3d(1, 0, 0);
    Goal goal;
    goal.p_W = Eigen::Vector3d(19, 0, 0);
    const PlanResult r = planner.Plan(start, goal, &world);
    std::cout << "seed " << seed << ": " << ToString(r.status) << " " << r.message << " | search "
              << r.search.expanded_nodes << " nodes " << r.frontend_s * 1e3 << " ms, refine " << r.backend_s * 1e3
              << " ms, attempts " << r.attempts << std::endl;
    if (!r.ok()) {
      EXPECT_FALSE(r.message.empty());
      EXPECT_EQ(r.trajectory, nullptr);
      continue;
    }
    ++success;
    // Independent re-check of the accepted trajectory on the world, with a finer sampling.
    VerifyParams fine;
    fine.sample_period_s = 0.002;
    const VerifyReport check = verify(*r.trajectory, world, limits, planner.ground_body_height_m(), fine);
    EXPECT_TRUE(check.ok) << "seed " << seed << ": " << check.reason;
    EXPECT_GT(check.flight_time_s, 0.0) << "seed " << seed << ": the fence must be flown over";
  }
  EXPECT_GE(success, trials - 2);  // measured: 10 of 10
}

}  // namespace
}  // namespace tabv::planner
