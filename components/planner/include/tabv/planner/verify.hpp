#pragma once
/// @file
/// Acceptance check of a refined trajectory before it is published (issue 12, item 3): speed,
/// acceleration, terrestrial heading rate and acceleration (eqs. 25-26) against the limits (times
/// limit_tolerance), clearance on the map against the vehicle radius, ground height on terrestrial
/// pieces, and the flatness map of the model (eqs. 8-14) along the trajectory: collective thrust
/// within [4 rotor_thrust_min_N, 4 rotor_thrust_max_N], terrestrial normal force >= 0 and the pitch
/// of eq. 9 solvable (T > m |a_l|).

#include <string>

#include "tabv/model/trajectory.hpp"
#include "tabv/planner/distance_field.hpp"
#include "tabv/planner/planner_params.hpp"

namespace tabv::planner {

/// What verify() found; ok == reason.empty().
struct VerifyReport {
  bool ok = false;
  std::string reason;  ///< first violation, with its time and value
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;
  double max_heading_rate_radps = 0.0;    ///< terrestrial pieces
  double max_heading_accel_radps2 = 0.0;  ///< terrestrial pieces
  double min_clearance_m = 0.0;
  double max_ground_deviation_m = 0.0;  ///< terrestrial pieces
  double min_thrust_N = 0.0;
  double max_thrust_N = 0.0;
  double min_normal_force_N = 0.0;  ///< terrestrial pieces
  double flight_time_s = 0.0;
  double length_m = 0.0;
  int samples = 0;
};

/// Samples the trajectory every params.sample_period_s (and at its end) and checks it.
/// ground_body_height_m: limits.ground_height_m + vehicle contact height.
VerifyReport verify(const model::Trajectory& trajectory, const DistanceField& field, const PlannerLimits& limits,
                    double ground_body_height_m, const VerifyParams& params = VerifyParams());

}  // namespace tabv::planner
