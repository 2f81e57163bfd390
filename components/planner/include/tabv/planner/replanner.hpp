#pragma once
/// @file
/// When to replan and from where, for the planner component (a plain class: the component feeds it
/// goals, maps, odometry and the trajectory in force, and plans when it says so).
///
/// Replans when the goal changes, when there is no trajectory, on a period, and when the map shows
/// the trajectory ahead within collision_check_horizon_s closer to an obstacle than the vehicle
/// radius plus collision_check_margin_m. A new trajectory starts lookahead_s ahead of now from the reference state of
/// the trajectory in force at that time (position, velocity, acceleration, heading, mode), so the reference the NMPC
/// tracks stays continuous; without one it starts from the odometry at rest. The planning window (where the ESDF is
/// built) is the box around start and goal grown by window_margin_m, from the ground to max_flight_height_m, and
/// clipped to the geofence when one is set.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tabv/model/trajectory.hpp"
#include "tabv/planner/distance_field.hpp"
#include "tabv/planner/types.hpp"

namespace tabv::planner {

/// The area plans stay in, in x and y (an operator's fence; the navigation harness sets the world's
/// bounds). The planning window is clipped to it: the search expands no node outside it and the
/// refiner's map-bounds term keeps the trajectory in. Both corners or neither (no fence).
struct Geofence {
  std::optional<Eigen::Vector2d> min_xy_m;  ///< lower x, y corner
  std::optional<Eigen::Vector2d> max_xy_m;  ///< upper x, y corner

  bool enabled() const { return min_xy_m.has_value() && max_xy_m.has_value(); }
  /// Whether (x, y) of p is inside the fence (always, without one).
  bool contains(const Eigen::Vector3d& p_W) const;

  template <class V>
  void visit(V& v) {
    v("min_xy_m", min_xy_m, {"m", {}, {}, "lower x, y corner of the area plans stay in (with max_xy_m)"});
    v("max_xy_m", max_xy_m, {"m", {}, {}, "upper x, y corner (with min_xy_m)"});
  }
  bool check_consistency(std::string* error) const;
};

struct ReplanParams {
  double replan_period_s = 2.0;            ///< replan this often while a goal is active
  double lookahead_s = 0.6;                ///< a new trajectory starts this far ahead of now (> planning latency)
  double collision_check_horizon_s = 4.0;  ///< how far ahead the trajectory is checked on each new map
  double collision_check_step_s = 0.05;    ///< sampling of that check
  /// The check asks for the vehicle radius plus this: the map's voxels, the tracking error and a
  /// pillar seen only in part would otherwise let a trajectory graze what it passes (the plans
  /// themselves keep d_s).
  double collision_check_margin_m = 0.1;
  double min_replan_interval_s = 0.5;  ///< never more often than this (map-triggered replans)
  double retry_interval_s = 1.0;       ///< after a failed plan, try again after this long
  double window_margin_m = 4.0;        ///< the planning window around start and goal
  double esdf_resolution_m = 0.1;      ///< voxel size of the planning ESDF
  double goal_reached_m = 0.3;         ///< no replanning within this distance of the goal
  Geofence geofence;                   ///< the area plans stay in (none by default)

  template <class V>
  void visit(V& v) {
    v("replan_period_s", replan_period_s, {"s", 0.1, 3600.0, "periodic replanning while a goal is active"});
    v("lookahead_s", lookahead_s, {"s", 0.0, 5.0, "a new trajectory starts this far ahead of now"});
    v("collision_check_horizon_s", collision_check_horizon_s,
      {"s", 0.1, 60.0, "how far ahead the trajectory is checked on the map"});
    v("collision_check_step_s", collision_check_step_s, {"s", 0.005, 1.0, "sampling of that check"});
    v("collision_check_margin_m", collision_check_margin_m,
      {"m", 0.0, 5.0, "the check asks for the vehicle radius plus this"});
    v("min_replan_interval_s", min_replan_interval_s, {"s", 0.0, 60.0, "no map-triggered replan more often"});
    v("retry_interval_s", retry_interval_s, {"s", 0.0, 60.0, "wait after a failed plan"});
    v("window_margin_m", window_margin_m, {"m", 0.5, 100.0, "planning window margin around start and goal"});
    v("esdf_resolution_m", esdf_resolution_m, {"m", 0.05, 1.0, "voxel size of the planning ESDF"});
    v("goal_reached_m", goal_reached_m, {"m", 0.0, 10.0, "no replanning this close to the goal"});
    v("geofence", geofence, {"", {}, {}, "the area plans stay in (x, y); none by default"});
  }
};

enum class ReplanReason { kNone, kNewGoal, kNoTrajectory, kPeriod, kCollisionAhead, kRetry };
const char* ToString(ReplanReason reason);

class Replanner {
 public:
  /// `clearance_m`: the trajectory ahead must keep at least this distance (the vehicle radius).
  Replanner(const ReplanParams& params, double clearance_m);

  /// A new goal (id changes) makes the next should_replan() say kNewGoal.
  void set_goal(const Goal& goal, std::uint64_t id);
  /// The trajectory now in force, starting at start_time_s (clock time).
  void set_trajectory(std::shared_ptr<const model::Trajectory> trajectory, double start_time_s, double planned_at_s);
  /// A plan attempt failed at t_s (retry after retry_interval_s).
  void plan_failed(double t_s);
  void clear_goal() { goal_.reset(); }

  /// Whether the trajectory in force, from t_s on for collision_check_horizon_s, comes closer to an
  /// obstacle of `field` than the vehicle radius plus collision_check_margin_m.
  bool collision_ahead(double t_s, const DistanceField& field) const;
  /// Whether to plan now. `field` (may be null) is the latest map for the collision check.
  ReplanReason should_replan(double t_s, const Eigen::Vector3d& p_W, const DistanceField* field) const;

  /// The start of a new plan made at t_s: the reference of the trajectory in force at
  /// t_s + lookahead_s, else the odometry (position, heading, mode) at rest. *start_time_s is the
  /// clock time the new trajectory starts at.
  /// lookahead_s < 0: ReplanParams::lookahead_s (a stop starts sooner, see the component).
  StartState start_state(double t_s, const Eigen::Vector3d& p_W, double yaw_rad, model::Mode mode, double* start_time_s,
                         double lookahead_s = -1.0) const;

  /// Box around start and goal grown by window_margin_m, z from ground_z to ground_z + height_m,
  /// clipped in x and y to the geofence. Along an axis where the start is outside the fence (pushed
  /// out) the box keeps window_margin_m around the start, so that the vehicle can plan its way back in.
  Eigen::AlignedBox3d window(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, double ground_z,
                             double height_m) const;

  const std::optional<Goal>& goal() const { return goal_; }
  std::uint64_t goal_id() const { return goal_id_; }
  const std::shared_ptr<const model::Trajectory>& trajectory() const { return trajectory_; }
  double trajectory_start_s() const { return start_time_s_; }
  const ReplanParams& params() const { return params_; }

 private:
  ReplanParams params_;
  double clearance_m_;
  std::optional<Goal> goal_;
  std::uint64_t goal_id_ = 0;
  bool goal_planned_ = false;
  std::shared_ptr<const model::Trajectory> trajectory_;
  double start_time_s_ = 0.0;
  double planned_at_s_ = -1e300;
  double failed_at_s_ = -1e300;
};

}  // namespace tabv::planner
