#pragma once
/// @file
/// The planner component's last resort: when no new plan is found while the trajectory in force
/// runs into what the map now shows, it stops the vehicle along its reference instead of following
/// that trajectory on.
#include <memory>

#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/planner_params.hpp"
#include "tabv/planner/types.hpp"
#include "tabv/planner/verify.hpp"

namespace tabv::planner {

struct BrakingResult {
  std::shared_ptr<const model::Trajectory> trajectory;  ///< null if no duration kept the limits
  VerifyReport verify;                                  ///< of the returned (or the last tried) one
  double duration_s = 0.0;
};

/// One quintic piece (the s = 3 MINCO piece) from the state `start` (p0, v0, a0) to rest at
/// p1 = p0 + v0 T / 2 (a constant deceleration's stopping point), with the end acceleration of a
/// terrestrial rest end (-eta rest_accel_mps2 along the heading, so that eq. 8's heading stays
/// defined) or 0 in the air. Terrestrial pieces stay at the start's height. T starts at
/// 3 |v0| / a_max (at least 0.5 s) and grows by 1.5x (up to 4 times) until the speed,
/// acceleration, heading-rate and flatness checks of verify() pass on free space (clearance is not
/// asked: stopping short of an obstacle is the point, and a stop that cannot is still the slower
/// impact).
BrakingResult braking_trajectory(const StartState& start, const PlannerLimits& limits, double rest_accel_mps2,
                                 const model::VehicleParams& vehicle, const VerifyParams& verify_params = {});

}  // namespace tabv::planner
