// The mission component: the goal sequencer (goal_sequencer.hpp) on DDS. It hands the planner one
// goal at a time (latched, so a late planner gets it), advances when the vehicle is within the
// goal's tolerance, and reports a goal not reached within its timeout as unreachable (the mission
// then goes on or stops, as the goal file says). Its status carries the current goal and progress.
//
// Ports
// | port     | dir | IDL type           | rate                          | QoS      |
// |----------|-----|--------------------|-------------------------------|----------|
// | odom     | in  | tabv::msgs::Odometry | odometry rate (drives it)   | reliable |
// | goal     | out | tabv::msgs::Goal   | at each new goal              | latched  |
// | mission_ack | out | tabv::msgs::Clock | check_period_s (stamp checked) | reliable |
// | ~/status | out | tabv::msgs::Status | status_period_s and events    | reliable |
#include <cmath>
#include <cstdint>
#include <string>

#include "tabv/mission/goal_sequencer.hpp"
#include "tabv/model/msg_checks.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::mission {

struct MissionParams {
  std::string goals_file;
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  double start_delay_s = 0.5;
  double status_period_s = 0.5;
  double check_period_s = 0.1;
  template <class V>
  void visit(V& v) {
    v("goals_file", goals_file, {"", {}, {}, "goal file (mission README)", config::kRequired});
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params (body height of ground goals); empty: the paper's vehicle"});
    v("start_delay_s", start_delay_s, {"s", 0.0, 3600.0, "clock time of the first goal"});
    v("status_period_s", status_period_s, {"s", 0.01, 3600.0, "status period"});
    v("check_period_s", check_period_s,
      {"s", 0.005, 10.0, "goals are checked on odometry stamps that are multiples of this (sim: planner_period_s)"});
  }
};

class MissionComponent final : public Component {
 public:
  using Params = MissionParams;  // what `tabv params` lists

  explicit MissionComponent(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<MissionParams>()),
        vehicle_(p_.vehicle_file.empty()
                     ? model::VehicleParams{}
                     : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"))),
        sequencer_(load(ctx.resolve_path(p_.goals_file, "goals_file"))),
        goal_pub_(ctx.advertise<tabv_msgs_Goal>("goal", QosProfile::latched())),
        ack_pub_(ctx.advertise<tabv_msgs_Clock>("mission_ack", QosProfile::reliable())),
        check_period_ns_(static_cast<int64_t>(std::llround(p_.check_period_s * 1e9))),
        status_(ctx) {
    set_string(goal_->header.frame_id, "world");
    // Only the samples at checks reach the component (a filter on its reader): the others would
    // wake it 200 times a second of sim time for nothing.
    SubscribeOptions checks;
    checks.filter = [](const void* sample, void* arg) {
      return static_cast<const tabv_msgs_Odometry*>(sample)->header.stamp_ns % *static_cast<const int64_t*>(arg) == 0;
    };
    checks.filter_arg = &check_period_ns_;
    ctx.subscribe<tabv_msgs_Odometry>(
        "odom", QosProfile::reliable(), [this](const tabv_msgs_Odometry& m) { on_odometry(m); }, checks);
    ctx.log().info("%zu goals from %s", sequencer_.goals().size(), p_.goals_file.c_str());
  }

 private:
  static GoalSequencer load(const std::string& path) { return GoalSequencer(load_goal_file(path)); }

  // Checks on the odometry stamps that are multiples of check_period_s, each acknowledged on
  // mission_ack after any new goal is out (the simulator's wait_mission), so that goals change at
  // the same sim times in every run.
  void on_odometry(const tabv_msgs_Odometry& m) {
    if (m.header.stamp_ns % check_period_ns_ != 0) return;
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_)) {
      reject(*bad);  // a check at a time from another clock: no check, no ack
      return;
    }
    // A bad state is no check (the goal in force stays, and so does its timeout's clock); the
    // check is acknowledged all the same, so that the simulator's lockstep goes on.
    if (model::InputError bad = model::check_odometry(m, limits_)) {
      reject(*bad);
    } else {
      check(m);
    }
    tabv_msgs_Clock ack{m.header.stamp_ns};
    ack_pub_.publish(ack);
  }

  void reject(const std::string& why) {
    if (!rejected_odom_.add()) return;
    ctx_.log().warn("odom rejected: %s", why.c_str());
    status_.publish(StatusLevel::kWarn, "odom rejected: " + why, {{"rejected_odom", rejected_odom_.count()}});
  }

  void check(const tabv_msgs_Odometry& m) {
    const double t_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    GoalEvent event = GoalEvent::kNone;
    if (sequencer_.state() == MissionState::kWaiting) {
      if (t_s < p_.start_delay_s) return;
      event = sequencer_.start(t_s);
    } else {
      const Eigen::Vector3d p(m.p_W.x, m.p_W.y, m.p_W.z);
      const double yaw = model::yaw_rad_from_msg(m.q_WB);
      event = sequencer_.update(t_s, p, yaw, m.mode == tabv_msgs_MODE_TERRESTRIAL);
    }
    if (event == GoalEvent::kStarted || event == GoalEvent::kReached || event == GoalEvent::kUnreachable) {
      publish_goal(m.header.stamp_ns, event);
    }
    if (event == GoalEvent::kFinished || event == GoalEvent::kStopped) {
      ctx_.log().info("mission %s: %d of %zu goals reached, %d unreachable", to_string(sequencer_.state()),
                      sequencer_.reached(), sequencer_.goals().size(), sequencer_.unreachable());
    }
    if (event != GoalEvent::kNone || t_s >= next_status_s_) {
      next_status_s_ = t_s + p_.status_period_s;
      const StatusLevel level =
          event == GoalEvent::kUnreachable || event == GoalEvent::kStopped ? StatusLevel::kWarn : StatusLevel::kInfo;
      status_.publish(level, std::string("mission ") + to_string(sequencer_.state()) + ", " + to_string(event),
                      {{"time_s", t_s},  // the check's time (the stamp is the clock's, which may be later)
                       {"goal_index", static_cast<double>(sequencer_.current())},
                       {"goals_total", static_cast<double>(sequencer_.goals().size())},
                       {"goals_reached", static_cast<double>(sequencer_.reached())},
                       {"goals_unreachable", static_cast<double>(sequencer_.unreachable())},
                       {"distance_m", sequencer_.distance_m()},
                       {"goal_time_s", t_s - sequencer_.goal_started_s()},
                       {"done", sequencer_.state() == MissionState::kDone ? 1.0 : 0.0},
                       {"rejected_odom", rejected_odom_.count()}});
    }
  }

  void publish_goal(int64_t stamp_ns, GoalEvent why) {
    const GoalSpec& g = sequencer_.goal();
    goal_->header.stamp_ns = stamp_ns;
    goal_->id = sequencer_.goal_id();
    // A ground-only goal sits at the body height on wheels (the planner's terrestrial height).
    const double z = g.modes == GoalModes::kTerrestrial ? vehicle_.contact_height_m() : g.position_m.z();
    goal_->p_W = {g.position_m.x(), g.position_m.y(), z};
    goal_->has_heading = g.heading_rad.has_value();
    goal_->yaw_rad = g.heading_rad.value_or(0.0);
    goal_->allow_terrestrial = g.modes != GoalModes::kAerial;
    goal_->allow_aerial = g.modes != GoalModes::kTerrestrial;
    goal_->tolerance_m = g.tolerance_m;
    std::string error;
    if (!goal_pub_.publish(*goal_, &error)) {
      status_.publish(StatusLevel::kError, "cannot publish goal: " + error);
      return;
    }
    ctx_.log().info("goal %zu of %zu (%s): (%.2f, %.2f, %.2f)", sequencer_.current() + 1, sequencer_.goals().size(),
                    to_string(why), goal_->p_W.x, goal_->p_W.y, goal_->p_W.z);
  }

  Context& ctx_;
  MissionParams p_;
  model::VehicleParams vehicle_;
  GoalSequencer sequencer_;
  Publisher<tabv_msgs_Goal> goal_pub_;
  Publisher<tabv_msgs_Clock> ack_pub_;
  int64_t check_period_ns_;
  Message<tabv_msgs_Goal> goal_;
  StatusPublisher status_;
  double next_status_s_ = 0.0;
  model::InputLimits limits_;
  model::InputRejections rejected_odom_;
};

}  // namespace tabv::mission

TABV_REGISTER_COMPONENT(tabv::mission::MissionComponent, "tabv::mission::MissionComponent")
