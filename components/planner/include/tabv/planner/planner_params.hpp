#pragma once
/// @file
/// Parameters of the planner: the vehicle's motion limits (shared by the front end, the back end and
/// the verification), the kinodynamic search and the MINCO refinement (paper Sec. IV, VI-A).
///
/// Every struct lists its fields once in visit() as v("key", field, {unit, min, max, doc}), the
/// shape tabv::ParamSet::load() and model::RangeChecker both take.

#include <string>

namespace tabv::planner {

/// Motion limits and geometry. Defaults match config/vehicle.yaml and the NMPC's constraints:
/// a_max = 2 m/s^2 keeps the terrestrial pitch of eq. 9 (sin theta = m a_l / T) at most 0.4 with the
/// model's 4.5 N ground thrust (flatness needs m a_l < T), and v_max * Omega_max = 3 m/s^2 of lateral
/// acceleration needs m v Omega = 2.7 N of lateral wheel force, below mu F_n = 0.8 (m g - T) = 3.5 N.
/// How much closer than its start an escape (PlannerLimits::escape_min_clearance_m) may come: the
/// search's first primitives and verify() allow the same, for the field's variation between samples.
inline constexpr double kEscapeToleranceM = 0.01;

struct PlannerLimits {
  double max_speed_mps = 2.0;             ///< v_max of eq. 22 (paper Sec. VI-B: 2.0 m/s)
  double max_accel_mps2 = 2.0;            ///< a_max of eq. 23
  double max_heading_rate_radps = 1.5;    ///< Omega_max of eq. 28
  double max_heading_accel_radps2 = 3.0;  ///< alpha_max of eq. 29
  double safety_distance_m = 0.5;         ///< d_s of eq. 24, from the body centre to obstacles
  double vehicle_radius_m = 0.35;         ///< collision radius (arm 0.23 m + propeller; half track 0.28 m)
  /// A start closer to an obstacle than vehicle_radius_m (a stop next to a pillar seen late, the
  /// map refined under a waiting vehicle) but at least this far is planned from: until such a plan
  /// is clear by the radius it must not come closer than its start (the escape). Nearer starts are
  /// refused (start_in_collision). Equal to vehicle_radius_m: no escape.
  double escape_min_clearance_m = 0.2;
  double ground_height_m = 0.0;      ///< height of the ground plane in W
  double max_flight_height_m = 3.0;  ///< highest body height above the ground
  bool allow_reverse = false;        ///< eta = -1 allowed (the paper uses eta = 1 only)

  template <class V>
  void visit(V& v) {
    v("max_speed_mps", max_speed_mps, {"m/s", 0.1, 20.0, "v_max: speed limit (eq. 22)"});
    v("max_accel_mps2", max_accel_mps2, {"m/s^2", 0.1, 20.0, "a_max: acceleration limit (eq. 23)"});
    v("max_heading_rate_radps", max_heading_rate_radps,
      {"rad/s", 0.05, 10.0, "Omega_max: terrestrial heading-rate limit (eq. 28)"});
    v("max_heading_accel_radps2", max_heading_accel_radps2,
      {"rad/s^2", 0.05, 50.0, "alpha_max: terrestrial heading-acceleration limit (eq. 29)"});
    v("safety_distance_m", safety_distance_m, {"m", 0.0, 5.0, "d_s: obstacle distance the refinement keeps (eq. 24)"});
    v("vehicle_radius_m", vehicle_radius_m, {"m", 0.0, 5.0, "collision radius: the least accepted clearance"});
    v("escape_min_clearance_m", escape_min_clearance_m,
      {"m", 0.0, 5.0, "a start this close (< radius) is planned from, moving away first"});
    v("ground_height_m", ground_height_m, {"m", -100.0, 100.0, "height of the ground plane"});
    v("max_flight_height_m", max_flight_height_m, {"m", 0.2, 100.0, "highest flight height above the ground"});
    v("allow_reverse", allow_reverse, {"", {}, {}, "allow driving backwards (eta = -1)"});
  }
  /// Constraints between fields; writes "<field>: <reason>" and returns false when one fails.
  bool check_consistency(std::string* error) const;
  bool IsValid(std::string* error) const;
};

/// Kinodynamic hybrid-state A* (paper Sec. IV-A).
struct SearchParams {
  double primitive_duration_s = 0.5;  ///< duration of one motion primitive
  int accel_levels = 5;               ///< samples of a_l in [-a_max, a_max] (eq. 15), odd
  int yaw_rate_levels = 5;            ///< samples of Omega in [-Omega_max, Omega_max] (eq. 15), odd
  int aerial_accel_levels = 3;        ///< samples per axis of a in [-a_max, a_max]^3 (eq. 16), odd
  /// The primitives use this fraction of v_max, a_max and Omega_max, so that the seed path lies inside
  /// what the refinement aims at (RefinerOptions::limit_margin) and the refinement need not slow it.
  double limit_fraction = 0.8;
  double min_turn_speed_mps = 0.2;  ///< no heading change below this speed (the flat heading follows v)
  double aerial_cost_per_s = 1.0;   ///< energy cost per second of flight, on top of the time (1 per s)
  double takeoff_cost_s = 1.0;      ///< one-off cost of a takeoff, in seconds of driving
  double reverse_cost_per_s = 1.0;  ///< extra cost per second of reversing (when allowed)
  double heuristic_weight = 2.0;    ///< weight on the time-to-go estimate (> 1: greedier)
  /// Cell size of the 2-D obstacle-aware heuristic (Dolgov et al. 2008's "holonomic with
  /// obstacles" cost-to-go, with cells blocked on the ground costed as flight).
  double heuristic_resolution_m = 0.25;
  /// The 2-D cost-to-go is computed up to this multiple of the start's (cells beyond use that bound).
  double heuristic_extent = 1.5;
  double position_resolution_m = 0.2;       ///< cell size of the closed set
  double yaw_resolution_rad = 0.3927;       ///< yaw bin of terrestrial states (pi / 8)
  double speed_resolution_mps = 0.5;        ///< speed bin of terrestrial states
  double goal_tolerance_m = 0.4;            ///< position tolerance of the goal test
  double goal_heading_tolerance_rad = 0.5;  ///< heading tolerance of terrestrial goals
  double max_landing_height_m = 2.0;        ///< landing primitives start from at most this height above ground
  /// An aerial start at most this far above or below the flight band (a hover at the band's top, a
  /// stop's overshoot) is searched from the nearest height inside it.
  double start_band_tolerance_m = 0.2;
  int collision_checks_per_primitive = 8;  ///< distance-field samples per primitive
  int max_expansions = 200000;             ///< node expansions before giving up
  double max_time_s = 1.0;                 ///< wall-time budget

  template <class V>
  void visit(V& v) {
    v("primitive_duration_s", primitive_duration_s, {"s", 0.05, 5.0, "duration of one motion primitive"});
    v("accel_levels", accel_levels, {"", 3, 21, "samples of the longitudinal acceleration (odd)"});
    v("yaw_rate_levels", yaw_rate_levels, {"", 3, 21, "samples of the yaw rate (odd)"});
    v("aerial_accel_levels", aerial_accel_levels, {"", 3, 11, "samples per axis of the aerial acceleration (odd)"});
    v("limit_fraction", limit_fraction, {"", 0.1, 1.0, "fraction of the limits the primitives use"});
    v("min_turn_speed_mps", min_turn_speed_mps, {"m/s", 0.0, 5.0, "no heading change below this speed"});
    v("aerial_cost_per_s", aerial_cost_per_s, {"1", 0.0, 1000.0, "flight energy cost per second of flight"});
    v("takeoff_cost_s", takeoff_cost_s, {"s", 0.0, 1000.0, "one-off cost of a takeoff"});
    v("reverse_cost_per_s", reverse_cost_per_s, {"1", 0.0, 1000.0, "extra cost per second of reversing"});
    v("heuristic_weight", heuristic_weight, {"", 1.0, 10.0, "weight of the time-to-go heuristic"});
    v("heuristic_resolution_m", heuristic_resolution_m, {"m", 0.05, 10.0, "cell size of the 2-D heuristic grid"});
    v("heuristic_extent", heuristic_extent,
      {"", 1.0, 100.0, "the 2-D heuristic is computed up to this multiple of the start's cost-to-go"});
    v("position_resolution_m", position_resolution_m, {"m", 0.02, 5.0, "closed-set cell size"});
    v("yaw_resolution_rad", yaw_resolution_rad, {"rad", 0.01, 3.2, "closed-set yaw bin"});
    v("speed_resolution_mps", speed_resolution_mps, {"m/s", 0.01, 10.0, "closed-set speed bin"});
    v("goal_tolerance_m", goal_tolerance_m, {"m", 0.01, 10.0, "goal position tolerance"});
    v("goal_heading_tolerance_rad", goal_heading_tolerance_rad, {"rad", 0.01, 3.2, "goal heading tolerance"});
    v("max_landing_height_m", max_landing_height_m, {"m", 0.0, 100.0, "highest start of a landing primitive"});
    v("start_band_tolerance_m", start_band_tolerance_m,
      {"m", 0.0, 10.0, "an aerial start this far outside the flight band is searched from inside it"});
    v("collision_checks_per_primitive", collision_checks_per_primitive, {"", 2, 100, "distance samples per primitive"});
    v("max_expansions", max_expansions, {"", 1, 1.0e8, "node expansions before giving up"});
    v("max_time_s", max_time_s, {"s", 0.001, 600.0, "wall-time budget of one search"});
  }
  /// Constraints between fields; writes "<field>: <reason>" and returns false when one fails.
  bool check_consistency(std::string* error) const;
  bool IsValid(std::string* error) const;
};

/// MINCO refinement (paper Sec. IV-B) solved with Ceres L-BFGS.
struct RefinerOptions {
  double weight_time = 5.0;          ///< lambda_t (Sec. VI-A)
  double weight_state = 6.0;         ///< lambda_s
  double weight_collision = 100.0;   ///< lambda_c
  double weight_nonholonomic = 5.0;  ///< lambda_n
  /// Weight of the jerk energy int ||p'''||^2 dt (the control effort MINCO minimises), 1/(m^2/s^5).
  double weight_energy = 0.01;
  /// Height term inside J_s on terrestrial pieces: (p_z - z_ground)^2 times this (eq. 22 note).
  double ground_height_weight_per_m2 = 1000.0;
  /// Vertical acceleration term inside J_s on terrestrial pieces: a_z^2 times this. At a takeoff the
  /// acceleration is continuous, and a_z > 0 on the ground side would mean F_n < 0 (lift-off before
  /// the mode change); this keeps a_z ~ 0 there so the climb starts in the air.
  double ground_vertical_accel_weight_s4pm2 = 1000.0;
  /// Flight-band term inside J_s on aerial pieces: the height outside [ground body height,
  /// ground_height_m + max_flight_height_m], squared, times this. The search keeps its nodes inside
  /// the band, but the collision term pushes the polynomial away from obstacles, also upwards, and
  /// above the band the map has no data (a tall pillar's top there is unseen).
  double flight_band_weight_per_m2 = 1000.0;
  /// The penalties aim at this fraction of v_max, a_max, Omega_max and alpha_max: the sums only see
  /// the samples, and an exact penalty settles on the bound, so between samples it would be exceeded.
  double limit_margin = 0.85;
  int samples_per_piece = 16;  ///< kappa_i of the penalty sums
  /// Consecutive search primitives of one mode and direction merged into one MINCO piece (their inner
  /// end points dropped from q): fewer, longer pieces give a smoother initial guess (the primitives'
  /// yaw-rate steps are not interpolated) and fewer variables, so L-BFGS converges in fewer iterations.
  int primitives_per_piece = 3;
  /// Takeoff and landing points (between pieces of two modes) stay where the search put them
  /// instead of being L-BFGS variables. Off by default: on 50 navigation seeds (forest20, realistic
  /// plant) it reached 43 goals against 47 with free points; free, the refiner moved a takeoff of
  /// the fence20 navigation (seed 1) to 0.68 m before the fence, where the wheel hit it.
  bool fix_mode_switches = false;
  /// Heading-rate terms are off below this horizontal speed and fade in up to twice it (eqs. 25-26
  /// are singular at v = 0).
  double min_heading_speed_mps = 0.05;
  /// Acceleration along the heading at a terrestrial start or goal at rest, so that the heading of
  /// eq. 8 is defined there and equals the goal heading ("align the velocity with the heading").
  double rest_accel_mps2 = 1.0;
  int max_iterations = 150;
  double max_solver_time_s = 0.5;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-8;
  int lbfgs_rank = 16;

  template <class V>
  void visit(V& v) {
    v("weight_time", weight_time, {"", 0.0, 1.0e6, "lambda_t: total-time weight"});
    v("weight_state", weight_state, {"", 0.0, 1.0e6, "lambda_s: speed/acceleration limit weight"});
    v("weight_collision", weight_collision, {"", 0.0, 1.0e6, "lambda_c: obstacle weight"});
    v("weight_nonholonomic", weight_nonholonomic, {"", 0.0, 1.0e6, "lambda_n: heading rate/acceleration weight"});
    v("weight_energy", weight_energy, {"", 0.0, 1.0e6, "jerk-energy weight"});
    v("ground_height_weight_per_m2", ground_height_weight_per_m2,
      {"1/m^2", 0.0, 1.0e9, "terrestrial height deviation weight inside J_s"});
    v("limit_margin", limit_margin, {"", 0.1, 1.0, "fraction of the limits the penalties aim at"});
    v("ground_vertical_accel_weight_s4pm2", ground_vertical_accel_weight_s4pm2,
      {"s^4/m^2", 0.0, 1.0e9, "terrestrial vertical acceleration weight inside J_s"});
    v("flight_band_weight_per_m2", flight_band_weight_per_m2,
      {"1/m^2", 0.0, 1.0e9, "aerial height outside the flight band, weight inside J_s"});
    v("samples_per_piece", samples_per_piece, {"", 2, 1000, "kappa: penalty samples per piece"});
    v("primitives_per_piece", primitives_per_piece, {"", 1, 20, "search primitives merged into one MINCO piece"});
    v("fix_mode_switches", fix_mode_switches,
      {"", {}, {}, "takeoff and landing points stay where the search put them"});
    v("min_heading_speed_mps", min_heading_speed_mps, {"m/s", 0.0, 5.0, "no heading terms below this speed"});
    v("rest_accel_mps2", rest_accel_mps2, {"m/s^2", 0.0, 10.0, "acceleration along the heading at rest ends"});
    v("max_iterations", max_iterations, {"", 1, 1.0e6, "L-BFGS iterations"});
    v("max_solver_time_s", max_solver_time_s, {"s", 0.001, 600.0, "L-BFGS time budget"});
    v("function_tolerance", function_tolerance, {"", 0.0, 1.0, "relative cost change to stop"});
    v("gradient_tolerance", gradient_tolerance, {"", 0.0, 1.0, "gradient norm to stop"});
    v("lbfgs_rank", lbfgs_rank, {"", 1, 1000, "L-BFGS memory"});
  }
  bool IsValid(std::string* error) const;
};

/// Acceptance of a refined trajectory (verify()).
struct VerifyParams {
  double limit_tolerance = 1.05;            ///< limits are checked at this multiple (the benchmark's 1.05)
  double ground_height_tolerance_m = 0.05;  ///< |p_z - z_ground| on terrestrial pieces
  /// Aerial height accepted up to the band's top (ground_height_m + max_flight_height_m, or the start
  /// height when the start is above it) plus this.
  double flight_band_tolerance_m = 0.1;
  double sample_period_s = 0.01;       ///< sampling of the check
  double min_heading_speed_mps = 0.1;  ///< heading rate and acceleration are checked above this speed
  /// Terrestrial normal force accepted down to -this: the model's thrust blend (model/trajectory.hpp)
  /// meets the aerial thrust m |a + g| exactly at a takeoff, so F_n crosses 0 there by construction.
  double normal_force_tolerance_N = 0.1;

  template <class V>
  void visit(V& v) {
    v("limit_tolerance", limit_tolerance, {"", 1.0, 10.0, "factor on the limits"});
    v("ground_height_tolerance_m", ground_height_tolerance_m, {"m", 0.0, 1.0, "terrestrial height tolerance"});
    v("flight_band_tolerance_m", flight_band_tolerance_m, {"m", 0.0, 10.0, "aerial height tolerance above the band"});
    v("sample_period_s", sample_period_s, {"s", 1e-4, 1.0, "check sampling period"});
    v("min_heading_speed_mps", min_heading_speed_mps, {"m/s", 0.0, 5.0, "heading checks above this speed"});
    v("normal_force_tolerance_N", normal_force_tolerance_N,
      {"N", 0.0, 10.0, "terrestrial normal force accepted down to minus this"});
  }
  bool IsValid(std::string* error) const;
};

}  // namespace tabv::planner
