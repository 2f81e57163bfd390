#pragma once
/// @file
/// Small analytic worlds used by the scenario tests and the benchmark (obstacles stand on the ground
/// plane z = 0).

#include "tabv/planner/distance_field.hpp"

namespace tabv::planner {

/// 12 m x 8 m, a 0.2 m thick, 1 m high fence across the whole width at x = 5: no way around.
PrimitiveField fence_world();
/// 12 m x 10 m, a 0.3 m thick, 1 m high, 3 m wide wall at x = 4 with room to drive around it.
PrimitiveField low_wall_world();
/// 12 m x 12 m with no obstacles.
PrimitiveField open_world();

/// A seeded random forest of size_m x size_m (x in [0, size_m], y in [-size_m/2, size_m/2]): pillars
/// (cylinders, radius 0.3-0.6 m) at density_per_m2, 70 % low (0.8-1.25 m, flyable) and 30 % tall
/// (4 m, above the flight band), kept 2 m away from the start (1, 0) and the goal (size_m - 1, 0),
/// and one full-width fence (1 m high, 0.2 m thick) across the middle.
PrimitiveField random_forest_world(unsigned seed, double size_m = 20.0, double density_per_m2 = 0.1);

}  // namespace tabv::planner
