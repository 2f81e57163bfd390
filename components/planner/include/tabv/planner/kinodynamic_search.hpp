#pragma once
/// @file
/// Front end: hybrid-state A* over terrestrial and aerial motion primitives (paper Sec. IV-A).
///
/// Terrestrial primitives integrate the unicycle of eq. 15 (p_x' = v cos phi, p_y' = v sin phi,
/// v' = a, phi' = Omega) for primitive_duration_s with (a, Omega) sampled on a grid over
/// [-a_max, a_max] x [-Omega_max, Omega_max], at the ground body height. The heading only changes
/// while the vehicle moves (min_turn_speed_mps): the flat heading of eq. 8 follows the velocity, so a
/// turn on the spot is not a trajectory the back end can represent. The speed never changes sign
/// inside a primitive; with allow_reverse it may leave a stop backwards (eta = -1).
/// Aerial primitives integrate the double integrator of eq. 16 with a sampled on a grid over
/// [-a_max, a_max]^3, between the ground body height and max_flight_height_m.
/// Takeoff: from a terrestrial state, the aerial primitives with a_z > 0 starting from the state's
/// velocity (v along the heading, v_z = 0). Landing: from an aerial state at most max_landing_height_m
/// high, a cubic descent in z to the ground body height with v_z = 0 at touchdown (durations 1x and
/// 2x primitive_duration_s), horizontal velocity kept; the vehicle lands heading along its velocity.
///
/// Cost: time (1 per second) + aerial_cost_per_s per second of flight (the energy of flying grows
/// with flight time, so the vehicle drives where it can and flies where it must) + takeoff_cost_s per
/// takeoff + reverse_cost_per_s per second of reversing. Heuristic: heuristic_weight x the larger of
/// the straight-line time and a 2-D obstacle-aware cost-to-go (Dijkstra from the goal over a grid of
/// heuristic_resolution_m: driving cells at 1 / v_max per metre, cells blocked on the ground priced
/// as flight over their lowest clear height, with its climb and descent and a takeoff cost; see
/// kinodynamic_search.cpp). Collisions: the distance field at collision_checks_per_primitive samples
/// must be at least the planner's safety distance d_s (the back end keeps d_s; the acceptance check
/// needs the radius); a sample closer to the last queried one than that one's distance margin (in
/// L1, DistanceField's contract) is clear without a query.

#include <functional>
#include <string>
#include <vector>

#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/distance_field.hpp"
#include "tabv/planner/planner_params.hpp"
#include "tabv/planner/types.hpp"

namespace tabv::planner {

/// How a search ended.
enum class SearchStatus {
  kSuccess,
  kEmptyMap,      ///< no field or empty bounds
  kInvalidStart,  ///< non-finite start
  kInvalidGoal,   ///< non-finite goal, NaN heading of a terrestrial goal
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInCollision,  ///< closer than the vehicle radius to an obstacle
  kGoalInCollision,   ///< closer than the vehicle radius to an obstacle
  kNoPath,            ///< the open set ran empty
  kExpansionLimit,
  kTimeLimit,
};
const char* ToString(SearchStatus status);

/// Result of one search.
struct SearchSummary {
  SearchStatus status = SearchStatus::kNoPath;
  std::string message;
  int expanded_nodes = 0;
  int expanded_aerial_nodes = 0;  ///< of expanded_nodes, those in the air
  int generated_nodes = 0;
  double time_s = 0.0;
  double heuristic_time_s = 0.0;  ///< of time_s, building the 2-D cost-to-go grid
  double cost = 0.0;              ///< g of the goal node
  double length_m = 0.0;          ///< polyline length of the path
  double flight_time_s = 0.0;     ///< time spent in aerial primitives
  std::vector<PathPoint> path;    ///< start first; empty unless kSuccess
  bool ok() const { return status == SearchStatus::kSuccess; }
};

class KinodynamicSearch {
 public:
  /// Throws std::invalid_argument for invalid params. now_s: the clock of the time budget
  /// (default: steady clock), passed in so tests can use a fake one.
  KinodynamicSearch(const SearchParams& params, const PlannerLimits& limits, const model::VehicleParams& vehicle,
                    std::function<double()> now_s = {});

  SearchSummary Search(const StartState& start, const Goal& goal, const DistanceField* field) const;

  /// Body height of the terrestrial mode: ground_height_m + the vehicle's contact height.
  double ground_body_height_m() const { return ground_z_; }
  /// Checks of the bad-input cases only (kSuccess if the problem is well posed).
  SearchStatus CheckInput(const StartState& start, const Goal& goal, const DistanceField* field,
                          std::string* message) const;
  /// Where the search starts from: start.p_W, on the ground for a terrestrial start, and for an
  /// aerial one within start_band_tolerance_m of the flight band, at its nearest height inside.
  Eigen::Vector3d SearchStart(const StartState& start) const;

 private:
  SearchParams params_;
  PlannerLimits limits_;
  double ground_z_;
  std::function<double()> now_s_;
};

}  // namespace tabv::planner
