#include "tabv/mission/goal_sequencer.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "tabv/config/config.hpp"

namespace tabv::mission {

bool GoalFile::check_consistency(std::string* error) const {
  if (!goals.empty()) return true;
  *error = "goals: must list at least one goal";
  return false;
}

GoalFile parse_goal_yaml(const std::string& text, const std::string& name) {
  return config::load_node<GoalFile>(config::parse_text(text, name), config::Source(name));
}

GoalFile load_goal_file(const std::string& path) {
  return config::load_node<GoalFile>(config::parse_file(path, "goal file"), config::Source(path));
}

const char* to_string(MissionState state) {
  switch (state) {
    case MissionState::kWaiting:
      return "waiting";
    case MissionState::kActive:
      return "active";
    case MissionState::kDone:
      return "done";
    case MissionState::kStopped:
      return "stopped";
  }
  return "?";
}

const char* to_string(GoalEvent event) {
  switch (event) {
    case GoalEvent::kNone:
      return "none";
    case GoalEvent::kStarted:
      return "started";
    case GoalEvent::kReached:
      return "reached";
    case GoalEvent::kUnreachable:
      return "unreachable";
    case GoalEvent::kFinished:
      return "finished";
    case GoalEvent::kStopped:
      return "stopped";
  }
  return "?";
}

GoalSequencer::GoalSequencer(GoalFile file)
    : file_(std::move(file)), distance_m_(std::numeric_limits<double>::quiet_NaN()) {
  std::string error;
  if (!config::is_valid(file_, &error)) throw Error("goal file: " + error);
}

GoalEvent GoalSequencer::start(double t_s) {
  if (state_ != MissionState::kWaiting) return GoalEvent::kNone;
  state_ = MissionState::kActive;
  current_ = 0;
  goal_started_s_ = t_s;
  ++goal_id_;
  return GoalEvent::kStarted;
}

GoalEvent GoalSequencer::next(double t_s) {
  ++current_;
  distance_m_ = std::numeric_limits<double>::quiet_NaN();
  if (current_ >= file_.goals.size()) {
    state_ = MissionState::kDone;
    return GoalEvent::kFinished;
  }
  goal_started_s_ = t_s;
  ++goal_id_;
  return GoalEvent::kStarted;
}

GoalEvent GoalSequencer::update(double t_s, const Eigen::Vector3d& p_W, double yaw_rad, bool on_ground) {
  if (state_ != MissionState::kActive) return GoalEvent::kNone;
  if (!std::isfinite(t_s) || !p_W.allFinite() || !std::isfinite(yaw_rad)) return GoalEvent::kNone;
  const GoalSpec& g = file_.goals[current_];
  // A ground arrival (terrestrial-only goal, or the vehicle on the ground) is judged in xy: the goal's
  // z is not the body height on wheels.
  const bool planar = g.modes == GoalModes::kTerrestrial || on_ground;
  const Eigen::Vector3d d = g.position_m - p_W;
  distance_m_ = planar ? d.head<2>().norm() : d.norm();
  bool arrived = distance_m_ <= g.tolerance_m;
  if (arrived && g.heading_rad) {
    const double e = std::remainder(yaw_rad - *g.heading_rad, 2.0 * M_PI);
    arrived = std::abs(e) <= g.heading_tolerance_rad;
  }
  if (arrived) {
    ++reached_;
    const GoalEvent e = next(t_s);
    return e == GoalEvent::kFinished ? GoalEvent::kFinished : GoalEvent::kReached;
  }
  const double timeout_s = g.timeout_s.value_or(file_.default_timeout_s);
  if (t_s - goal_started_s_ > timeout_s) {
    ++unreachable_;
    if (file_.on_unreachable == OnUnreachable::kStop) {
      state_ = MissionState::kStopped;
      return GoalEvent::kStopped;
    }
    const GoalEvent e = next(t_s);
    return e == GoalEvent::kFinished ? GoalEvent::kFinished : GoalEvent::kUnreachable;
  }
  return GoalEvent::kNone;
}

}  // namespace tabv::mission
