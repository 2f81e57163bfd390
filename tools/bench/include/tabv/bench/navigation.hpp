#pragma once
/// @file
/// The navigation harness: runs a navigation graph (config/navigation.yaml: sim, mapping, planner,
/// mission, nmpc, indi in sim-time lockstep) in this process until the mission ends, records it
/// from outside the components (the simulator's ground truth and status, the trajectories, the
/// rotor commands, the mission's and planner's statuses) and computes the run's metrics. Used by
/// `tabv run --json/--report`, `tabv bench navigation` and the navigation test.
///
/// Energy model (energy_J): ideal momentum-theory hover power of each rotor, P_i = T_i^(3/2) /
/// sqrt(2 rho A), with air density rho = 1.225 kg/m^3 and A the disc area of the simulator's rotor
/// radius, divided by a figure of merit of 0.6 (small propellers: 0.5-0.7), summed over the four
/// commanded rotor thrusts and integrated over sim time. It counts thrust, not wheel losses.
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tabv/runtime/graph.hpp"  // RealtimeReport
#include "tabv/sim/world.hpp"

namespace tabv::bench {

/// How far (m) the body centre may go outside the world's x, y bounds before a run fails: about
/// the vehicle's reach to its rotor tips (a path along the border may bulge this far).
inline constexpr double kMaxOutsideBounds_m = 0.3;

struct NavigationProgress {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double distance_m = 0.0;
  int goals_reached = 0;
  int goals_total = 0;
  bool aerial = false;
  int replans = 0;
  int collisions = 0;
};

/// world_file and goals_file, when relative, are taken from the working directory (the graph's own
/// params resolve beside the graph file).
struct NavigationOptions {
  std::string graph_file;                 ///< default: config/navigation.yaml of the source tree
  std::optional<std::string> world_file;  ///< replaces the sim component's world_file
  std::optional<std::string> goals_file;  ///< replaces the mission component's goals_file
  std::optional<std::string> planner;     ///< replaces the planner component's planner (proposed|previous)
  /// Replaces the simulator's plant profile (ideal|realistic, sim param `plant`); INDI's
  /// lockstep_odometry_latency_s is then set to the plant's odometry latency.
  std::optional<std::string> plant;
  /// Replace these numeric params of the simulator component (e.g. the drop_*_fraction faults).
  std::map<std::string, double> sim_params;
  std::uint64_t seed = 1;         ///< the run's seed (the forest of a seeded world too)
  double max_sim_time_s = 150.0;  ///< the run fails when the mission has not ended by then
  double max_wall_time_s = 900.0;
  bool realtime = false;
  bool allow_library_paths = false;  ///< RunOptions::allow_library_paths (`--allow-library-paths`)
  /// Keep NavigationResult::path and each plan's points (what the report draws: about 4 kB per
  /// simulated second). Off, memory stays flat over long runs; the metrics are the same.
  bool keep_path = true;
  /// Called about twice a wall second while the run goes.
  std::function<void(const NavigationProgress&)> progress;
  /// Polled while the run goes; true ends it (Ctrl-C in `tabv run`), with failure "stopped".
  std::function<bool()> should_stop;
};

struct PathSample {
  double t_s;
  Eigen::Vector3d p_W;
  double speed_mps;
  bool aerial;
  double tracking_error_m;          ///< NaN while no trajectory is in force
  double yaw_rad = 0.0;             ///< heading of x_B projected on the ground plane
  double lateral_slip_mps = 0.0;    ///< horizontal velocity along the horizontal y_B (sideways), signed
  double heading_rate_radps = 0.0;  ///< z of the angular velocity in W
  double tilt_rad = 0.0;            ///< angle between z_B and z_W
};

struct PlannedTrajectory {
  std::uint64_t id = 0;
  double start_time_s = 0.0;
  std::vector<Eigen::Vector3d> points;  ///< sampled every 0.1 s
  std::vector<bool> aerial;
  /// Least true distance to an obstacle along the whole trajectory (terrestrial pieces at the
  /// contact height), and when (clock time); infinity without a world file.
  double true_min_clearance_m = std::numeric_limits<double>::infinity();
  double true_min_clearance_time_s = 0.0;
};

struct NavigationResult {
  std::string plant;     ///< the simulator's plant profile (ideal|realistic)
  bool success = false;  ///< every goal reached, no collision, no lockstep timeout, mission ended in time
  std::string failure;   ///< why not (empty on success)
  int goals_reached = 0;
  int goals_total = 0;
  int goals_unreachable = 0;
  int collisions = 0;
  /// Least true distance (sim::World, ground excluded) of the body centre to an obstacle surface,
  /// and when; the vehicle's parts reach about 0.3 m from the centre (rotor tips).
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double min_clearance_time_s = 0.0;
  /// The same for the reference in force (what the planner asked for, on the true world).
  double min_reference_clearance_m = std::numeric_limits<double>::infinity();
  double min_reference_clearance_time_s = 0.0;
  int lockstep_timeouts = 0;
  int dropped_clouds = 0;          ///< of which depth clouds
  int dropped_sensor_samples = 0;  ///< clouds, IMU and rotor-speed samples the simulator did not publish (faults)
  double distance_m = 0.0;
  double flight_distance_m = 0.0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  int replans = 0;
  int plan_failures = 0;
  int late_plans = 0;
  double tracking_rmse_m = 0.0;
  double energy_J = 0.0;
  int mode_switches = 0;  ///< takeoffs and landings (contact changes that last 0.1 s)
  std::string world_file;
  std::uint64_t seed = 0;
  std::vector<PathSample> path;  ///< ground truth at 20 Hz (empty without NavigationOptions::keep_path)
  std::vector<PlannedTrajectory> trajectories;
  std::vector<Eigen::Vector3d> mapped_voxels;  ///< occupied voxels of the last occupancy map
  double map_resolution_m = 0.1;
  std::vector<sim::Obstacle> obstacles;  ///< the true world (as the simulator built it)
  Eigen::Vector2d bounds_min_xy_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d bounds_max_xy_m = Eigen::Vector2d::Zero();
  /// Farthest the body centre went outside those bounds in x, y (0 inside them). Beyond
  /// kMaxOutsideBounds_m the run fails: it went around the world's obstacles, not through them.
  double max_outside_bounds_m = 0.0;
  /// The loops' rates against the wall clock (Graph::realtime_report); `measured` only with
  /// NavigationOptions::realtime (`tabv run --realtime` prints it and adds it to --json).
  RealtimeReport realtime;
};

/// Sets the planner component's replan.geofence (the area plans stay in) to the given x, y bounds
/// unless the graph gives one; true when it did. Without a fence the planner drives around a fence
/// that spans the world by leaving the world.
bool fence_planner_to_world(GraphSpec* spec, const Eigen::Vector2d& min_xy_m, const Eigen::Vector2d& max_xy_m);
/// The same with the bounds of the simulator component's world_file (relative to graph_file); false
/// without a simulator, a world file or a planner. Throws tabv::Error for a bad world file.
bool fence_planner_to_world(GraphSpec* spec, const std::string& graph_file);

/// Runs one navigation. Throws tabv::Error for a bad graph or options.
NavigationResult run_navigation(const NavigationOptions& options);

/// The JSON of issue 13 (goals_reached, goals_total, success, collisions, distance_m, ...).
nlohmann::json to_json(const NavigationResult& result);

/// A self-contained HTML report (inline SVG, no network): the map from above (true obstacles, what
/// the map saw), the planned trajectories and the path coloured by mode, altitude and speed over
/// time, the tracking error, and the summary table.
std::string html_report(const NavigationResult& result);

}  // namespace tabv::bench
