#pragma once
/// @file
/// The paper's planning benchmark (Sec. VI-C, Fig. 8) as a harness: per trial a seeded forest from
/// a world file (trial i of a run with seed S uses seed S + i), the map known (the world's
/// ground-truth ESDF), one plan from the world's start to its goal with tabv::planner::Planner, and
/// an independent check of the returned trajectory on the TRUE world (not the planner's verify()):
///
///   * collision: sim::World::signed_distance(p) >= vehicle radius at every sample (the ground is
///     not an obstacle), aerial samples not below the ground contact height;
///   * map: inside the world's xy bounds and below its ceiling; reported (left_map), a failure
///     only with CheckParams::strict_map (the success criterion does not include it, and
///     the true world is free beyond the bounds);
///   * limits (x limit_tolerance, 1.05): speed and acceleration (horizontal on terrestrial pieces,
///     where the reference holds the contact height; 3-D in the air), and on terrestrial pieces the
///     heading rate and heading acceleration of eq. 8 (phi = atan2(v_y, v_x), computed here from the
///     flat derivatives, above min_heading_speed_mps where the heading is defined);
///   * ground height: |p_z - contact height| <= ground_height_tolerance_m on terrestrial pieces.
///
/// Samples every check_period_s (2 ms) and at the end. Used by bench_planning (`tabv bench
/// planning`) and the benchmark's test.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tabv/model/trajectory.hpp"
#include "tabv/planner/types.hpp"
#include "tabv/sim/world.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::bench {

/// The independent check of a trajectory on the true world (see the file comment).
struct TrajectoryCheck {
  bool ok = false;
  /// First violation's kind: "collision", "below_ground", "out_of_map", "speed", "acceleration",
  /// "heading_rate", "heading_acceleration", "ground_height" (empty when ok).
  std::string reason;
  std::string detail;       ///< the first violation with its time and value
  bool collision = false;   ///< any obstacle or ground violation
  bool infeasible = false;  ///< any limit or ground-height violation (map too with strict_map)
  bool left_map = false;    ///< outside the xy bounds or above the ceiling somewhere
  double max_map_excursion_m = 0.0;
  std::string left_map_detail;  ///< where it first left
  double min_clearance_m = 0.0;
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;
  double max_heading_rate_radps = 0.0;
  double max_heading_accel_radps2 = 0.0;
  double max_ground_deviation_m = 0.0;
  double length_m = 0.0;
  double flight_length_m = 0.0;
  double duration_s = 0.0;
  double flight_time_s = 0.0;
  int samples = 0;
};

struct CheckParams {
  double check_period_s = 0.002;
  double limit_tolerance = 1.05;
  double ground_height_tolerance_m = 0.05;
  bool strict_map = false;  ///< leaving the map fails the trial
  double min_heading_speed_mps = 0.1;
  double max_speed_mps = 2.0;
  double max_accel_mps2 = 2.0;
  double max_heading_rate_radps = 1.5;
  double max_heading_accel_radps2 = 3.0;
  double vehicle_radius_m = 0.35;
  double ground_body_height_m = 0.0;  ///< ground height + the vehicle's contact height
};

TrajectoryCheck check_trajectory(const model::Trajectory& trajectory, const sim::World& world,
                                 const CheckParams& params);

struct PlanningTrial;

struct PlanningOptions {
  /// Default: config/worlds/forest50.yaml of the source tree. Ignored when world is set.
  std::string world_file;
  std::optional<sim::WorldFile> world;  ///< a parsed world file (tests)
  int trials = 500;
  std::uint64_t seed = 1;  ///< trial i uses seed + i
  /// "proposed" (the paper's planner) or "previous" (the RA-L 2022-style baseline,
  /// tabv/baseline/previous_planner.hpp); anything else throws.
  std::string planner = "proposed";
  /// With planner "previous": also plan each trial with the proposed planner on the same world and
  /// ESDF (PlanningResult::comparison, the table's comparison column).
  bool compare_with_proposed = true;
  double esdf_resolution_m = 0.1;
  double esdf_max_distance_m = 2.0;  ///< as the planner component's default
  /// Wall-time budget of one search (SearchParams::max_time_s); unset = the planner's default (1 s).
  std::optional<double> search_time_budget_s;
  CheckParams check;     ///< limits are taken from the planner's; the rest from here
  std::string dump_dir;  ///< if set: one JSON per trial (world + trajectory)
  /// Called after every trial (index, result so far).
  std::function<void(int trial, int trials, const PlanningTrial&)> progress;
};

struct PlanningTrial {
  int index = 0;
  std::uint64_t seed = 0;
  bool success = false;
  /// Failure kind (empty on success): the check's reason for a returned trajectory, else the
  /// planner's: "no_path", "search_time_limit", "search_expansion_limit", "refine_failed",
  /// "planner_infeasible", "invalid_input", "at_goal", "exception".
  std::string failure;
  std::string detail;
  std::string planner_status;
  std::string planner_message;
  bool planner_verify_ok = false;  ///< the planner's own verify() verdict (shown, not used)
  int attempts = 0;
  double frontend_ms = 0.0;  ///< PlanResult::frontend_s
  double backend_ms = 0.0;   ///< PlanResult::backend_s
  double total_ms = 0.0;     ///< wall time of Planner::Plan (search, refinement, verification, retries)
  double esdf_ms = 0.0;      ///< ground-truth ESDF build (not planning time)
  int search_expansions = 0;
  double heuristic_ms = 0.0;  ///< of frontend_ms, the 2-D cost-to-go grid (last search attempt)
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::vector<planner::PathPoint> path;                 ///< the front end's path (last search)
  std::shared_ptr<const model::Trajectory> trajectory;  ///< null unless the planner returned one
  TrajectoryCheck check;                                ///< valid when trajectory is set
};

struct Stats {
  double mean = 0.0, median = 0.0, p95 = 0.0;
};
Stats stats(std::vector<double> values);

struct PlanningResult {
  PlanningOptions options;
  std::string world_file;
  sim::WorldFile world;  ///< the parsed world file
  double ceiling_m = 0.0;
  double search_time_budget_s = 0.0;
  std::vector<PlanningTrial> trials;
  int successes = 0;
  int collisions = 0;  ///< returned trajectories that hit an obstacle or the ground
  int infeasible = 0;  ///< returned trajectories that broke a limit or the ground height (the map with strict_map)
  int left_map = 0;    ///< returned trajectories that left the map (see TrajectoryCheck::left_map)
  std::map<std::string, int> failures;
  double wall_time_s = 0.0;  ///< of the whole run (both planners with a comparison)
  /// The proposed planner on the same trials (planner "previous" with compare_with_proposed).
  std::shared_ptr<PlanningResult> comparison;
};

/// The world of trial `trial` of a run (rebuilt from the world file and the trial's seed).
sim::World trial_world(const PlanningResult& result, int trial);

/// Runs the benchmark. Throws tabv::Error for bad options (unknown planner, a bad world file).
PlanningResult run_planning(const PlanningOptions& options);

/// The benchmark's JSON (trials, success_rate, mean_length_m, mean_flight_fraction, frontend_ms,
/// backend_ms, total_ms as {mean, median, p95}, infeasible, collisions, failures, per_trial), and
/// with a comparison the proposed planner's the same way under "proposed" (without per_trial).
nlohmann::json to_json(const PlanningResult& result);

/// A world's instantiated obstacles (shape, kind, centre, sizes, yaw, base and height) with its
/// bounds, ceiling and seed.
nlohmann::json world_to_json(const sim::World& world, std::uint64_t seed);
/// A trajectory's pieces (duration, mode, direction, coefficients c0..c5 as [x, y, z]).
nlohmann::json trajectory_to_json(const model::Trajectory& trajectory);

/// SVG of one trial from above: obstacles by kind, the front-end path, the trajectory coloured by
/// mode, start and goal.
std::string trial_svg(const sim::World& world, const PlanningTrial& trial);

/// Markdown table of the run beside the comparison's (if any) and the paper's figures.
std::string summary_table(const PlanningResult& result);

}  // namespace tabv::bench
