// The NMPC component: a thin adapter over tabv::nmpc::Controller (paper Sec. V-A, eqs. 30-33).
//
// Ports
// | port        | dir | IDL type                   | rate                        | QoS      |
// |-------------|-----|----------------------------|-----------------------------|----------|
// | odom        | in  | tabv::msgs::Odometry       | >= control_rate_hz (drives) | reliable |
// | trajectory  | in  | tabv::msgs::Trajectory     | on each new plan            | latched  |
// | control_cmd | out | tabv::msgs::ControlCommand | control_rate_hz (200 Hz)    | reliable |
// | ~/status    | out | tabv::msgs::Status         | status_period_s (10 Hz)     | reliable |
//
// A tick runs when an odometry sample arrives at least one control period after the previous tick:
// the feedback phase computes the command from that state (stamped with the state's time, which
// the simulator's lockstep waits for), publishes it, then runs the preparation phase for the next
// tick. A trajectory that arrived with the state is taken first. Until the first trajectory the
// controller holds the first measured pose (param hold_before_first_trajectory, HoldReference); when
// the trajectory's publisher leaves (the planner's process ended) it stops (stop_trajectory) and stays. On the wall
// clock a watchdog timer at the control rate keeps commands coming when odometry stops, and the controller's
// stale-state fallback takes over (the command says so in the status).
//
// The ticks are the loop "control", declared at control_rate_hz (Context::declare_rate): each is due
// when the odometry sample it answers was written (the watchdog's at its own time), and
// `tabv run --realtime` reports whether they kept the rate.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tabv/model/msg_checks.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/nmpc/controller.hpp"
#include "tabv/nmpc/hold_reference.hpp"
#include "tabv/nmpc/trajectory_reference.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::nmpc {

/// The component's params: its files and status period, then every NmpcParams field at the same
/// level (listed by `tabv params tabv_nmpc_component`).
struct NmpcComponentParams {
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  NmpcParams nmpc;
  double status_period_s = 0.1;
  double terrestrial_thrust_N = model::FlatnessParams{}.terrestrial_thrust_N;
  bool hold_before_first_trajectory = true;
  double stop_decel_mps2 = 1.0;
  template <class V>
  void visit(V& v) {
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params file (model library format); empty: the paper's vehicle"});
    v("", nmpc, {});
    v("status_period_s", status_period_s, {"s", 0.001, 3600.0, "status period"});
    v("terrestrial_thrust_N", terrestrial_thrust_N, {"N", 0.0, 100.0, "constant ground reference thrust"});
    v("hold_before_first_trajectory", hold_before_first_trajectory,
      {"", {}, {}, "until the first trajectory, hold the first measured pose (else rotors idle)"});
    v("stop_decel_mps2", stop_decel_mps2,
      {"m/s^2", 0.05, 20.0, "peak deceleration of the stop when the trajectory's publisher leaves"});
  }
};

namespace {
NmpcComponentParams load_params(Context& ctx) {
  const NmpcComponentParams p = ctx.params().load<NmpcComponentParams>();
  std::string error;
  if (!p.nmpc.IsValid(&error)) throw Error("component '" + ctx.name() + "': NMPC params: " + error);
  return p;
}
}  // namespace

class NmpcComponent final : public Component {
 public:
  using Params = NmpcComponentParams;

  explicit NmpcComponent(Context& ctx)
      : ctx_(ctx),
        p_(load_params(ctx)),
        vehicle_(p_.vehicle_file.empty()
                     ? model::VehicleParams{}
                     : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"))),
        params_(p_.nmpc),
        status_period_s_(p_.status_period_s),
        controller_(params_, vehicle_),
        period_s_(1.0 / params_.control_rate_hz),
        rate_(ctx.declare_rate("control", params_.control_rate_hz)),
        cmd_pub_(ctx.advertise<tabv_msgs_ControlCommand>("control_cmd")),
        status_(ctx) {
    flatness_.terrestrial_thrust_N = p_.terrestrial_thrust_N;
    flatness_map_ = std::make_unique<model::FlatnessMap>(vehicle_, flatness_);
    set_string(cmd_->header.frame_id, "body");
    trajectory_sub_ = ctx.subscribe<tabv_msgs_Trajectory>("trajectory", QosProfile::latched(),
                                                          [this](const tabv_msgs_Trajectory& m) { on_trajectory(m); });
    odom_sub_ = ctx.subscribe<tabv_msgs_Odometry>("odom", QosProfile::reliable(),
                                                  [this](const tabv_msgs_Odometry& m) { on_odometry(m); });
    if (ctx.clock().type() == ClockType::kWall) {
      ctx.add_timer(period_s_, [this] {
        const double now = ctx_.clock().now_s();
        if (have_state_ && now - last_tick_s_ > 1.5 * period_s_) tick(now);
      });
    }
  }

 private:
  // A rejected sample: one status naming the topic and the field, the counters.
  void reject(const char* topic, model::InputRejections* counter, const std::string& why) {
    if (!counter->add()) return;
    ctx_.log().warn("%s rejected: %s", topic, why.c_str());
    status_.publish(StatusLevel::kWarn, std::string(topic) + " rejected: " + why,
                    {{"rejected_odom", rejected_odom_.count()}, {"rejected_trajectory", rejected_trajectory_.count()}});
  }

  void on_trajectory(const tabv_msgs_Trajectory& m) {
    // Latched: a late start gets an old plan, so only a stamp from the future is wrong.
    model::InputError bad = model::check_trajectory(m, limits_);
    if (!bad) bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_, false);
    if (bad) {
      reject("trajectory", &rejected_trajectory_, *bad);  // the reference in force stays
      return;
    }
    try {
      auto trajectory = std::make_shared<const model::Trajectory>(model::trajectory_from_msg(m, vehicle_, flatness_));
      // Used from the first state after its stamp: a plan made on the state at t (the planner's
      // check) may arrive while the tick at t runs, and must not be used by it in one run and not in
      // another.
      pending_reference_ =
          std::make_shared<TrajectoryReference>(trajectory, static_cast<double>(m.start_time_ns) * 1e-9);
      pending_stamp_ns_ = m.header.stamp_ns;
      ctx_.log().info("trajectory %llu: %zu pieces, %.2f s", static_cast<unsigned long long>(m.id),
                      trajectory->num_pieces(), trajectory->duration_s());
    } catch (const std::exception& e) {
      reject("trajectory", &rejected_trajectory_, e.what());
    }
  }

  void on_odometry(const tabv_msgs_Odometry& m) {
    trajectory_sub_.poll();  // a plan that arrived with this state is used for it (repeatable runs)
    if (pending_reference_ && pending_stamp_ns_ < m.header.stamp_ns) {
      controller_.set_reference(std::move(pending_reference_));
      pending_reference_.reset();
      holding_for_lost_planner_ = false;
    }
    // A stamp from another clock is not a tick time: no answer (on the wall clock the watchdog
    // ticks on with the old estimate).
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_)) {
      reject("odom", &rejected_odom_, *bad);
      return;
    }
    model::InputError bad = model::check_odometry(m, limits_);
    std::string why;
    if (!bad && !model::state_from_odometry(m, &estimate_.x, &estimate_.mode, &why)) bad = why;
    if (bad) {
      // The tick is answered all the same (lockstep waits for it) from the last good estimate: the
      // controller's stale-state fallback (safe command) takes over once it is too old.
      reject("odom", &rejected_odom_, *bad);
    } else {
      estimate_.stamp_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
      have_state_ = true;
      // The planner's process has gone (no publisher of the trajectory matched any more) while a
      // plan it made on a map that stopped growing is still ahead: stop (stop_trajectory: brake on
      // the ground, to a hover in the air) and stay until a new trajectory comes. Any publisher of
      // `trajectory` that ends counts (a `tabv topic pub --once`, a `bag play`).
      const bool planner_here = trajectory_sub_.matched() > 0;
      if (had_planner_ && !planner_here && !holding_for_lost_planner_ && !pending_reference_) {
        const double now_s = ctx_.clock().type() == ClockType::kSim ? estimate_.stamp_s : ctx_.clock().now_s();
        auto stop = stop_trajectory(estimate_, vehicle_, flatness_, p_.stop_decel_mps2);
        controller_.set_reference(std::make_shared<TrajectoryReference>(stop, now_s));
        holding_for_lost_planner_ = true;
        ctx_.log().warn("the trajectory's publisher left: stopping in %.2f s, then holding until a new trajectory",
                        stop->duration_s());
        status_.publish(StatusLevel::kWarn, "trajectory publisher lost: stopping", {});
      }
      had_planner_ = had_planner_ || planner_here;
      // Before the first plan: stand still where the vehicle is (HoldReference), so that a centre
      // of mass off the axle does not tip the idle vehicle over on its two wheels.
      if (p_.hold_before_first_trajectory && !controller_.has_reference()) {
        controller_.set_reference(std::make_shared<HoldReference>(*flatness_map_, estimate_));
        ctx_.log().info("holding at (%.2f, %.2f, %.2f) m until the first trajectory", estimate_.x(0), estimate_.x(1),
                        estimate_.x(2));
      }
    }
    // Sim time: the tick time is the sample's time (lockstep). Wall time: the clock's now.
    const double stamp_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    const double now = ctx_.clock().type() == ClockType::kSim ? stamp_s : ctx_.clock().now_s();
    if (now - last_tick_s_ >= period_s_ - 1e-6) tick(now, m.header.stamp_ns, odom_sub_.source_time_ns());
  }

  // `written_ns`: when the odometry sample answered was written (-1: a watchdog tick).
  void tick(double t_now_s, int64_t stamp_ns = -1, int64_t written_ns = -1) {
    rate_.tick(stamp_ns >= 0 ? stamp_ns : static_cast<int64_t>(std::llround(t_now_s * 1e9)), written_ns);
    last_tick_s_ = t_now_s;
    const Command c = controller_.compute(estimate_, t_now_s, &summary_);
    cmd_->header.stamp_ns = stamp_ns >= 0 ? stamp_ns : static_cast<int64_t>(std::llround(t_now_s * 1e9));
    cmd_->thrust_N = c.thrust_N;
    cmd_->torque_B = {c.torque_B_Nm.x(), c.torque_B_Nm.y(), c.torque_B_Nm.z()};
    cmd_->alpha_B = {c.alpha_B_radps2.x(), c.alpha_B_radps2.y(), c.alpha_B_radps2.z()};
    cmd_->mode = model::mode_to_msg(c.mode);
    cmd_pub_.publish(*cmd_);
    controller_.prepare(t_now_s + period_s_);
    if (t_now_s >= next_status_s_ - 1e-9) {  // tolerance: tick times are sums of rounded periods
      next_status_s_ = t_now_s + status_period_s_;
      const bool ok = summary_.fallback == FallbackLevel::kNone;
      status_.publish(ok ? StatusLevel::kInfo : StatusLevel::kWarn,
                      std::string(ToString(summary_.status)) + ", fallback " + ToString(summary_.fallback),
                      {{"solve_ms", summary_.feedback_time_s * 1e3},
                       {"preparation_ms", summary_.preparation_time_s * 1e3},
                       {"qp_iterations", static_cast<double>(summary_.qp_iterations)},
                       {"cost", summary_.cost},
                       {"active_bounds", static_cast<double>(summary_.active_bounds)},
                       {"active_constraints", static_cast<double>(summary_.active_constraints)},
                       {"fallback", static_cast<double>(static_cast<int>(summary_.fallback))},
                       {"mode_switches", static_cast<double>(summary_.mode_switches)},
                       {"aerial_override_stages", static_cast<double>(summary_.aerial_override_stages)},
                       {"disturbance_air_x_mps2", summary_.disturbance_air_W_mps2.x()},
                       {"disturbance_air_y_mps2", summary_.disturbance_air_W_mps2.y()},
                       {"disturbance_air_z_mps2", summary_.disturbance_air_W_mps2.z()},
                       {"disturbance_ground_mps2", summary_.disturbance_ground_mps2},
                       {"rejected_odom", rejected_odom_.count()},
                       {"rejected_trajectory", rejected_trajectory_.count()}});
    }
  }

  Context& ctx_;
  NmpcComponentParams p_;
  std::shared_ptr<TrajectoryReference> pending_reference_;
  int64_t pending_stamp_ns_ = 0;
  model::VehicleParams vehicle_;
  NmpcParams params_;
  model::FlatnessParams flatness_;
  std::unique_ptr<model::FlatnessMap> flatness_map_;  // of flatness_: the hold reference's
  double status_period_s_;
  Controller controller_;
  double period_s_;
  RateMonitor rate_;
  Publisher<tabv_msgs_ControlCommand> cmd_pub_;
  StatusPublisher status_;
  Subscription trajectory_sub_;
  Subscription odom_sub_;
  Message<tabv_msgs_ControlCommand> cmd_;
  StateEstimate estimate_;
  ControlSummary summary_;
  bool have_state_ = false;
  bool had_planner_ = false;               ///< a trajectory publisher was matched once
  bool holding_for_lost_planner_ = false;  ///< stopped (stop_trajectory) since it left, until a new trajectory
  double last_tick_s_ = -1e18;
  double next_status_s_ = 0.0;
  model::InputLimits limits_;
  model::InputRejections rejected_odom_;
  model::InputRejections rejected_trajectory_;
};

}  // namespace tabv::nmpc

TABV_REGISTER_COMPONENT(tabv::nmpc::NmpcComponent, "tabv::nmpc::NmpcComponent")
