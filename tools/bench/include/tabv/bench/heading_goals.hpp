#pragma once
/// @file
/// The paper's Fig. 5 planning comparison (Sec. VI-B.1) as a harness: a sequence of terrestrial
/// goals with headings (config/goals/heading_goals.yaml) arranged so that the straight line to the
/// next goal points behind or beside the vehicle; each goal is planned by the planner component
/// (proposed, or the previous RA-L 2022-style planner of components/baseline) and tracked by NMPC +
/// INDI in the simulator, through the graph config/heading_goals.yaml (open world, no obstacles),
/// with the navigation harness (navigation.hpp) recording the ground truth. `tabv bench control
/// --case heading-goals` runs it.
///
/// Metrics over the ground truth at 20 Hz while on the ground (contact), after the mission starts:
///   * max_lateral_slip_mps: the largest |v . y_B| (horizontal velocity sideways to the heading);
///     the wheels forbid it, so a trajectory that asks for it is not followed (Fig. 5b);
///   * max_heading_rate_radps: the largest |w_z| (z of the angular velocity in W);
///   * crashed: a collision reported by the simulator, or a tilt above crash_tilt_rad.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tabv/bench/navigation.hpp"

namespace tabv::bench {

struct HeadingGoalsOptions {
  std::string planner = "proposed";  ///< proposed | previous
  std::uint64_t seed = 1;
  std::string graph_file;  ///< default: config/heading_goals.yaml of the source tree
  std::string goals_file;  ///< default: config/goals/heading_goals.yaml of the source tree
  double max_sim_time_s = 240.0;
  double max_wall_time_s = 900.0;
  double crash_tilt_rad = 1.0;  ///< a tilt (angle of z_B from z_W) above this counts as a crash
};

struct HeadingGoal {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
};

struct HeadingGoalsResult {
  HeadingGoalsOptions options;
  NavigationResult run;  ///< the recorded run (goals reached, lockstep timeouts, path with yaw, slip, heading rate)
  std::vector<HeadingGoal> goals;
  int goals_total = 0;  ///< of the goal file (the run's count when it reported one)
  double max_lateral_slip_mps = 0.0;
  double max_heading_rate_radps = 0.0;
  double max_tilt_rad = 0.0;
  bool crashed = false;
};

/// Runs the case. Throws tabv::Error for bad options (planner not proposed|previous, bad files).
HeadingGoalsResult run_heading_goals(const HeadingGoalsOptions& options);

/// goals_reached, goals_total, max_lateral_slip_mps, max_heading_rate_radps, crashed,
/// lockstep_timeouts, and the run's summary (navigation to_json) under "run".
nlohmann::json to_json(const HeadingGoalsResult& result);

/// The path from above (Fig. 5b): the planned trajectories dashed, the driven path coloured by
/// lateral slip, heading arrows along it every 0.5 s, the goals with their headings.
std::string heading_goals_svg(const HeadingGoalsResult& result);

}  // namespace tabv::bench
