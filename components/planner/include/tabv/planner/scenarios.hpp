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

}  // namespace tabv::planner
