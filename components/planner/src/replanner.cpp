#include "tabv/planner/replanner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tabv/config/config.hpp"

namespace tabv::planner {

const char* ToString(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::kNone:
      return "none";
    case ReplanReason::kNewGoal:
      return "new goal";
    case ReplanReason::kNoTrajectory:
      return "no trajectory";
    case ReplanReason::kPeriod:
      return "period";
    case ReplanReason::kCollisionAhead:
      return "collision ahead";
    case ReplanReason::kRetry:
      return "retry";
  }
  return "?";
}

bool Geofence::contains(const Eigen::Vector3d& p_W) const {
  if (!enabled()) return true;
  return p_W.x() >= min_xy_m->x() && p_W.x() <= max_xy_m->x() && p_W.y() >= min_xy_m->y() && p_W.y() <= max_xy_m->y();
}

bool Geofence::check_consistency(std::string* error) const {
  if (min_xy_m.has_value() != max_xy_m.has_value()) {
    if (error != nullptr)
      *error = std::string(min_xy_m ? "max_xy_m" : "min_xy_m") + ": must be given with the other corner";
    return false;
  }
  if (enabled() && !(min_xy_m->x() < max_xy_m->x() && min_xy_m->y() < max_xy_m->y())) {
    if (error != nullptr) *error = "max_xy_m: must be above min_xy_m in x and y";
    return false;
  }
  return true;
}

Replanner::Replanner(const ReplanParams& params, double clearance_m) : params_(params), clearance_m_(clearance_m) {
  std::string error;
  if (!config::is_valid(params_, &error)) throw std::invalid_argument("ReplanParams: " + error);
}

void Replanner::set_goal(const Goal& goal, std::uint64_t id) {
  if (goal_ && id == goal_id_) return;
  goal_ = goal;
  goal_id_ = id;
  goal_planned_ = false;
}

void Replanner::set_trajectory(std::shared_ptr<const model::Trajectory> trajectory, double start_time_s,
                               double planned_at_s) {
  trajectory_ = std::move(trajectory);
  start_time_s_ = start_time_s;
  planned_at_s_ = planned_at_s;
  goal_planned_ = true;
}

void Replanner::plan_failed(double t_s) {
  failed_at_s_ = t_s;
  planned_at_s_ = t_s;
  goal_planned_ = true;  // the goal was tried: the retry interval applies now
}

ReplanReason Replanner::should_replan(double t_s, const Eigen::Vector3d& p_W, const DistanceField* field) const {
  if (!goal_) return ReplanReason::kNone;
  if (!goal_planned_) return ReplanReason::kNewGoal;
  const bool failed_last = failed_at_s_ >= planned_at_s_;
  if (failed_last) return t_s - failed_at_s_ >= params_.retry_interval_s ? ReplanReason::kRetry : ReplanReason::kNone;
  if (!trajectory_) return ReplanReason::kNoTrajectory;
  const double to_goal = (goal_->p_W - p_W).norm();
  if (to_goal <= params_.goal_reached_m) return ReplanReason::kNone;
  const double t_traj = t_s - start_time_s_;
  // A trajectory that has ended short of the goal (a partial plan) is replanned at once.
  if (t_traj > trajectory_->duration_s()) return ReplanReason::kPeriod;
  if (field != nullptr && t_s - planned_at_s_ >= params_.min_replan_interval_s && collision_ahead(t_s, *field)) {
    return ReplanReason::kCollisionAhead;
  }
  if (t_s - planned_at_s_ >= params_.replan_period_s) return ReplanReason::kPeriod;
  return ReplanReason::kNone;
}

bool Replanner::collision_ahead(double t_s, const DistanceField& field) const {
  if (!trajectory_) return false;
  const double t_traj = t_s - start_time_s_;
  const double end = std::min(trajectory_->duration_s(), t_traj + params_.collision_check_horizon_s);
  Eigen::Vector3d derivs[5];
  for (double t = std::max(0.0, t_traj); t <= end; t += params_.collision_check_step_s) {
    trajectory_->flat_derivatives(t, derivs);
    if (field.distance(derivs[0]) < clearance_m_ + params_.collision_check_margin_m) return true;
  }
  return false;
}

StartState Replanner::start_state(double t_s, const Eigen::Vector3d& p_W, double yaw_rad, model::Mode mode,
                                  double* start_time_s, double lookahead_s) const {
  StartState s;
  const double lookahead = lookahead_s < 0.0 ? params_.lookahead_s : lookahead_s;
  if (trajectory_) {
    const double t_start = t_s + lookahead;
    const double t_traj = t_start - start_time_s_;
    if (t_traj >= 0.0 && t_traj <= trajectory_->duration_s()) {
      const model::TrajectorySample sample = trajectory_->evaluate(t_traj);
      s.p_W = sample.flat.p_W;
      s.v_W = sample.flat.v_W;
      s.a_W = sample.flat.a_W;
      s.heading_rad = sample.ref.psi_rad;
      s.mode = sample.mode;
      const Eigen::Vector2d heading(std::cos(s.heading_rad), std::sin(s.heading_rad));
      s.speed_mps = heading.dot(sample.flat.v_W.head<2>());
      *start_time_s = t_start;
      return s;
    }
  }
  s.p_W = p_W;
  s.heading_rad = yaw_rad;
  s.mode = mode;
  *start_time_s = t_s + lookahead;
  return s;
}

Eigen::AlignedBox3d Replanner::window(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, double ground_z,
                                      double height_m) const {
  Eigen::AlignedBox3d box(start_W);
  box.extend(goal_W);
  const Eigen::Vector3d margin(params_.window_margin_m, params_.window_margin_m, 0.0);
  Eigen::Vector3d lo = box.min() - margin;
  Eigen::Vector3d hi = box.max() + margin;
  const Geofence& fence = params_.geofence;
  if (fence.enabled()) {
    lo.head<2>() = lo.head<2>().cwiseMax(*fence.min_xy_m);
    hi.head<2>() = hi.head<2>().cwiseMin(*fence.max_xy_m);
    for (int axis = 0; axis < 2; ++axis) {  // pushed out along an axis: room to plan back in
      if (start_W[axis] < (*fence.min_xy_m)[axis] || start_W[axis] > (*fence.max_xy_m)[axis]) {
        lo[axis] = std::min(lo[axis], start_W[axis] - margin[axis]);
        hi[axis] = std::max(hi[axis], start_W[axis] + margin[axis]);
      }
    }
  }
  lo.z() = ground_z;
  hi.z() = ground_z + height_m;
  return Eigen::AlignedBox3d(lo, hi);
}

}  // namespace tabv::planner
