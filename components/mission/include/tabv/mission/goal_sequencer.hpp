#pragma once
/// @file
/// Goal files and the goal sequencer: a list of goals handed to the planner one at a time,
/// advanced when the vehicle is within tolerance, skipped (or the mission stopped) when a goal is
/// not reached within its timeout. A plain library; the mission component publishes its goals.
///
/// Goal file (config/goals/*.yaml; strict, read by the config loader):
///
///     on_unreachable: skip          # skip | stop: what a goal's timeout does to the mission
///     default_timeout_s: 120        # per goal, unless the goal gives timeout_s
///     goals:
///       - position_m: [20, 0, 0]    # z is ignored when the goal is reached on the ground
///         heading_rad: 0.0          # optional: a terrestrial arrival with this heading
///         modes: any                # any | terrestrial | aerial: how it may be reached
///         tolerance_m: 0.5
///         heading_tolerance_rad: 0.5
///         timeout_s: 60             # optional
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tabv::mission {

/// How a goal may be reached.
enum class GoalModes { kAny, kTerrestrial, kAerial };
/// What a goal's timeout does to the mission.
enum class OnUnreachable { kSkip, kStop };

struct GoalSpec {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  std::optional<double> heading_rad;
  GoalModes modes = GoalModes::kAny;
  double tolerance_m = 0.5;
  double heading_tolerance_rad = 0.5;
  std::optional<double> timeout_s;

  template <class V>
  void visit(V& v);
};

struct GoalFile {
  OnUnreachable on_unreachable = OnUnreachable::kSkip;
  double default_timeout_s = 120.0;
  std::vector<GoalSpec> goals;

  template <class V>
  void visit(V& v);
  /// At least one goal; writes "<field>: <reason>" and returns false otherwise.
  bool check_consistency(std::string* error) const;
};

/// Throws tabv::Error "<file>:<line>: key '<key>' <problem>".
GoalFile load_goal_file(const std::string& path);
GoalFile parse_goal_yaml(const std::string& text, const std::string& name_for_errors);

/// The state of the mission.
enum class MissionState { kWaiting, kActive, kDone, kStopped };
const char* to_string(MissionState state);

/// What one update changed.
enum class GoalEvent { kNone, kStarted, kReached, kUnreachable, kFinished, kStopped };
const char* to_string(GoalEvent event);

/// Steps through a goal file. Time is passed in (sim or wall seconds).
class GoalSequencer {
 public:
  explicit GoalSequencer(GoalFile file);

  /// Starts the first goal at time t_s (nothing happens before).
  GoalEvent start(double t_s);
  /// One vehicle pose: advances on arrival (within tolerance_m, and heading_tolerance_rad of a
  /// goal's heading) and on timeout. Poses that are not finite are ignored (kNone).
  GoalEvent update(double t_s, const Eigen::Vector3d& p_W, double yaw_rad, bool on_ground);

  MissionState state() const { return state_; }
  /// Index of the active goal (goals().size() once the mission has ended).
  std::size_t current() const { return current_; }
  const GoalSpec& goal() const { return file_.goals[current_]; }
  const std::vector<GoalSpec>& goals() const { return file_.goals; }
  /// Increases with every goal handed out (the Goal message's id).
  std::uint64_t goal_id() const { return goal_id_; }
  int reached() const { return reached_; }
  int unreachable() const { return unreachable_; }
  /// Distance from the last pose to the active goal (xy for a ground arrival), m; NaN before any.
  double distance_m() const { return distance_m_; }
  double goal_started_s() const { return goal_started_s_; }

 private:
  GoalEvent next(double t_s);

  GoalFile file_;
  MissionState state_ = MissionState::kWaiting;
  std::size_t current_ = 0;
  std::uint64_t goal_id_ = 0;
  int reached_ = 0;
  int unreachable_ = 0;
  double distance_m_;
  double goal_started_s_ = 0.0;
};

template <class V>
void GoalSpec::visit(V& v) {
  v("position_m", position_m, {"m", -1e5, 1e5, "goal position in W (z ignored on the ground)", true});
  v("heading_rad", heading_rad, {"rad", -100.0, 100.0, "arrival heading (terrestrial arrivals)"});
  v("modes", modes, {"", {}, {}, "any, terrestrial or aerial: how the goal may be reached"});
  v("tolerance_m", tolerance_m, {"m", 0.01, 100.0, "reached within this distance"});
  v("heading_tolerance_rad", heading_tolerance_rad, {"rad", 0.001, 3.15, "and within this heading error"});
  v("timeout_s", timeout_s, {"s", 0.1, 1e6, "unreachable after this long (default: default_timeout_s)"});
}

template <class V>
void GoalFile::visit(V& v) {
  v("on_unreachable", on_unreachable, {"", {}, {}, "skip or stop: what a goal's timeout does"});
  v("default_timeout_s", default_timeout_s, {"s", 0.1, 1e6, "timeout of goals that give none"});
  v("goals", goals, {"", {}, {}, "the goals, in order", true});
}

}  // namespace tabv::mission

namespace tabv::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<mission::GoalModes> {
  static constexpr std::pair<mission::GoalModes, const char*> kValues[] = {
      {mission::GoalModes::kAny, "any"},
      {mission::GoalModes::kTerrestrial, "terrestrial"},
      {mission::GoalModes::kAerial, "aerial"}};
};
template <>
struct EnumNames<mission::OnUnreachable> {
  static constexpr std::pair<mission::OnUnreachable, const char*> kValues[] = {{mission::OnUnreachable::kSkip, "skip"},
                                                                               {mission::OnUnreachable::kStop, "stop"}};
};
}  // namespace tabv::config
