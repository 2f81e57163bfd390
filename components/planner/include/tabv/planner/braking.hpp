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
  std::shared_ptr<const model::Trajectory> trajectory;  ///< the stop (never null)
  /// Whether it keeps the limits. When no duration does (a start state that is itself beyond one,
  /// such as a heading acceleration inherited at t = 0 while turning slowly), `trajectory` is the
  /// one tried whose worst ratio of speed, acceleration, heading rate or heading acceleration to its
  /// limit is least: a stop beyond a limit is still safer than the trajectory it replaces.
  bool within_limits = false;
  VerifyReport verify;  ///< of the returned one
  /// Its largest ratio of speed, acceleration, heading rate or heading acceleration to the limit.
  double worst_limit_ratio = 0.0;
  double duration_s = 0.0;
};

/// One quintic piece (the s = 3 MINCO piece) from the state `start` (p0, v0, a0) to rest at
/// p1 = p0 + v0 T / 2 (a constant deceleration's stopping point), with the end acceleration of a
/// terrestrial rest end (-eta rest_accel_mps2 along the heading, so that eq. 8's heading stays
/// defined) or 0 in the air. Terrestrial pieces stay at the start's height. T starts at
/// 1.5 |v0| / a_max (at least 0.5 s) and grows by 1.2x (up to 9 times) until the speed,
/// acceleration, heading-rate and flatness checks of verify() pass on free space (clearance is not
/// asked: stopping short of an obstacle is the point, and a stop that cannot is still the slower
/// impact); if none passes, the one least beyond the limits is returned with within_limits false.
BrakingResult braking_trajectory(const StartState& start, const PlannerLimits& limits, double rest_accel_mps2,
                                 const model::VehicleParams& vehicle, const VerifyParams& verify_params = {});

}  // namespace tabv::planner
