// The INDI component: a thin adapter over tabv::indi::Indi (paper Sec. V-B, eqs. 34-37).
//
// Ports
// | port             | dir | IDL type                       | rate               | QoS      |
// |------------------|-----|--------------------------------|--------------------|----------|
// | imu              | in  | tabv::msgs::Imu                | 1 kHz (drives it)  | reliable |
// | rotor_speed      | in  | tabv::msgs::RotorSpeeds        | 1 kHz (polled)     | reliable |
// | control_cmd      | in  | tabv::msgs::ControlCommand     | 200 Hz (NMPC)      | reliable |
// | rotor_thrust_cmd | out | tabv::msgs::RotorThrustCommand | one per IMU sample | reliable |
// | ~/status         | out | tabv::msgs::Status             | 10 Hz              | reliable |
//
// Each IMU sample produces one rotor command stamped with the IMU sample's time (the simulator's
// lockstep waits for exactly that stamp). Before using the sample the component polls the control
// command and rotor speed inputs, so it always acts on the newest of each whatever order the
// executor served them in (deterministic lockstep runs). A control command stamped later than the
// IMU sample (the NMPC may answer a newer state while INDI still works on an older sample) is kept
// until an IMU sample of its time arrives (in lockstep with odometry latency L, of its time + L: see
// below). Times are the message stamps.
//
// Lockstep (`lockstep_control_period_s` > 0, sim graphs): the controller above answers states at
// multiples of that period. An IMU sample at t is then answered only once the control command
// stamped floor((t - L) / period) * period is here (at most `lockstep_timeout_s` of wall time
// later), so that a run does not depend on which of two threads was faster. L =
// `lockstep_odometry_latency_s` is the simulator's odometry latency (sim param
// realistic.latency.odometry_s): the newest state the controller can have answered at t is L old. A timeout fails the
// run (Context::fail_run: `tabv run` stops and exits with status 1).
//
// The 1 kHz loop is the answer to each IMU sample (answer_imu), not a timer: it is declared as the
// loop "control" at `rate_hz` (Context::declare_rate), each answer due when its IMU sample was
// written (so a wait for the control command counts as lateness), and `tabv run --realtime`
// reports whether it kept the rate. The wall timer below is only the lockstep timeout's watchdog.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "tabv/indi/indi.hpp"
#include "tabv/model/msg_checks.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::indi {

/// The component's params: its files, status and lockstep settings, then every IndiParams field
/// at the same level (listed by `tabv params tabv_indi_component`).
struct IndiComponentParams {
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  IndiParams indi;
  double status_period_s = 0.1;
  double lockstep_control_period_s = 0.0;
  double lockstep_timeout_s = 0.05;
  double lockstep_odometry_latency_s = 0.0;
  template <class V>
  void visit(V& v) {
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params file (model library format); empty: the paper's vehicle"});
    v("", indi, {});
    v("status_period_s", status_period_s, {"s", 0.001, 3600.0, "status period"});
    v("lockstep_control_period_s", lockstep_control_period_s,
      {"s", 0.0, 1.0, "period of the control commands to wait for; 0: do not wait"});
    v("lockstep_timeout_s", lockstep_timeout_s, {"s", 1e-4, 10.0, "longest wait for a command"});
    v("lockstep_odometry_latency_s", lockstep_odometry_latency_s,
      {"s", 0.0, 1.0, "the simulator's odometry latency: the command owed at t answers the state of t - this"});
  }
};

class IndiComponent final : public Component {
 public:
  using Params = IndiComponentParams;

  explicit IndiComponent(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<IndiComponentParams>()),
        vehicle_(p_.vehicle_file.empty()
                     ? model::VehicleParams{}
                     : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"))),
        params_(p_.indi),
        status_period_s_(p_.status_period_s),
        lockstep_period_ns_(static_cast<int64_t>(std::llround(1e9 * p_.lockstep_control_period_s))),
        lockstep_timeout_ns_(static_cast<int64_t>(std::llround(1e9 * p_.lockstep_timeout_s))),
        lockstep_latency_ns_(static_cast<int64_t>(std::llround(1e9 * p_.lockstep_odometry_latency_s))),
        indi_(make_indi(vehicle_, params_)),
        rate_(ctx.declare_rate("control", params_.rate_hz)),
        cmd_pub_(ctx.advertise<tabv_msgs_RotorThrustCommand>("rotor_thrust_cmd")),
        status_(ctx) {
    // In lockstep the newest command INDI may use is up to L + one period old: it must not be
    // stale already, or INDI would run on its safe command for the whole run.
    if (p_.lockstep_control_period_s > 0.0 &&
        p_.lockstep_odometry_latency_s + p_.lockstep_control_period_s >= params_.stale_command_timeout_s) {
      throw Error("component '" + ctx.name() + "': lockstep_odometry_latency_s + lockstep_control_period_s (" +
                  std::to_string(p_.lockstep_odometry_latency_s + p_.lockstep_control_period_s) +
                  " s) must be below stale_command_timeout_s (" + std::to_string(params_.stale_command_timeout_s) +
                  " s)");
    }
    set_string(cmd_->header.frame_id, "body");
    control_sub_ = ctx.subscribe<tabv_msgs_ControlCommand>(
        "control_cmd", QosProfile::reliable(), [this](const tabv_msgs_ControlCommand& m) { on_control(m); });
    // Read only when an IMU sample is answered (answer_imu polls it): a rotor speed sample does
    // not wake the executor (the simulator writes it just before the IMU sample of its step).
    SubscribeOptions polled;
    polled.wake = false;
    speed_sub_ = ctx.subscribe<tabv_msgs_RotorSpeeds>(
        "rotor_speed", QosProfile::reliable(),
        [this](const tabv_msgs_RotorSpeeds& m) {
          // A bad sample leaves the last good speeds (their age shows in the INDI's checks).
          model::InputError bad = model::check_rotor_speeds(m, limits_);
          if (!bad) bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_);
          if (bad) return reject("rotor_speed", &rejected_rotor_speed_, *bad);
          for (int i = 0; i < 4; ++i) measurement_.rotor_speed_rpm[static_cast<size_t>(i)] = m.speed_rpm[i];
          measurement_.rotor_speed_stamp_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
        },
        polled);
    imu_sub_ =
        ctx.subscribe<tabv_msgs_Imu>("imu", QosProfile::reliable(), [this](const tabv_msgs_Imu& m) { on_imu(m); });
    if (lockstep_period_ns_ > 0) {
      ctx.add_wall_timer(0.01, [this] {  // only notices a lockstep timeout
        if (imu_waiting_ && steady_ns() - imu_wait_since_ns_ > lockstep_timeout_ns_) {
          if (timeouts_ == 0) {
            ctx_.fail_run("lockstep timeout: no control command for an IMU sample");  // logs it as an error
          } else if (timeouts_ < 10) {
            ctx_.log().warn("lockstep: no control command for the IMU sample; going on without");
          }
          ++timeouts_;
          answer_imu();
        }
      });
    }
  }

 private:
  static Indi make_indi(const model::VehicleParams& vehicle, const IndiParams& params) {
    std::string error;
    if (!params.IsValid(&error)) throw Error("INDI params: " + error);
    return Indi(vehicle, params);
  }

  static int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  // A rejected sample: one status naming the topic and the field, and the counters.
  void reject(const char* topic, model::InputRejections* counter, const std::string& why) {
    if (!counter->add()) return;
    ctx_.log().warn("%s rejected: %s", topic, why.c_str());
    status_.publish(StatusLevel::kWarn, std::string(topic) + " rejected: " + why,
                    {{"rejected_control_cmd", rejected_control_cmd_.count()},
                     {"rejected_rotor_speed", rejected_rotor_speed_.count()},
                     {"rejected_imu", rejected_imu_.count()}});
  }

  void on_control(const tabv_msgs_ControlCommand& m) {
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_)) {
      return reject("control_cmd", &rejected_control_cmd_, *bad);  // not even an answer for lockstep
    }
    newest_command_ns_ = std::max(newest_command_ns_, m.header.stamp_ns);
    if (model::InputError bad = model::check_control_command(m, limits_)) {
      // The controller answered, with nothing usable: the last good command stays in force (the
      // INDI's safe command once it is too old), and an IMU sample waiting for it is answered.
      reject("control_cmd", &rejected_control_cmd_, *bad);
      if (imu_waiting_ && command_is_here()) answer_imu();
      return;
    }
    if (pending_count_ == kPending) {  // full: drop the oldest
      for (int i = 1; i < kPending; ++i) pending_[i - 1] = pending_[i];
      --pending_count_;
    }
    Pending& p = pending_[pending_count_++];
    p.stamp_ns = m.header.stamp_ns;
    IndiCommand& c = p.command;
    c.thrust_N = m.thrust_N;
    c.torque_B_Nm = {m.torque_B.x, m.torque_B.y, m.torque_B.z};
    c.alpha_B_radps2 = {m.alpha_B.x, m.alpha_B.y, m.alpha_B.z};
    c.mode = m.mode == tabv_msgs_MODE_TERRESTRIAL ? model::Mode::kTerrestrial : model::Mode::kAerial;
    if (imu_waiting_ && command_is_here()) answer_imu();
  }

  // In lockstep: the command the controller owes for the waiting IMU sample has arrived. The first
  // state the controller answers is at one period (the simulator's odometry starts there).
  bool command_is_here() const {
    if (lockstep_period_ns_ <= 0) return true;
    const int64_t state_ns = imu_->header.stamp_ns - lockstep_latency_ns_;
    if (state_ns <= 0) return true;
    const int64_t expected = (state_ns / lockstep_period_ns_) * lockstep_period_ns_;
    return expected <= 0 || newest_command_ns_ >= expected;
  }

  // Hands INDI every pending command stamped at most t_ns, oldest first.
  void apply_commands_up_to(int64_t t_ns) {
    int used = 0;
    while (used < pending_count_ && pending_[used].stamp_ns <= t_ns) {
      const CommandCheck check =
          indi_.set_command(pending_[used].command, static_cast<double>(pending_[used].stamp_ns) * 1e-9);
      if (check != CommandCheck::kAccepted && rejected_logged_++ < 10) {
        ctx_.log().warn("control command rejected: %s", ToString(check));
      }
      ++used;
    }
    for (int i = used; i < pending_count_; ++i) pending_[i - used] = pending_[i];
    pending_count_ -= used;
  }

  void on_imu(const tabv_msgs_Imu& m) {
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_)) {
      return reject("imu", &rejected_imu_, *bad);  // no time to answer at
    }
    if (imu_waiting_) answer_imu();  // a newer sample: the older one is answered as it is
    if (model::InputError bad = model::check_imu(m, limits_)) {
      // Answered all the same (the simulator's lockstep waits for it) with the last good rotor
      // command: INDI does not step on a measurement it cannot use.
      reject("imu", &rejected_imu_, *bad);
      cmd_->header.stamp_ns = m.header.stamp_ns;
      cmd_pub_.publish(*cmd_);
      return;
    }
    imu_->header.stamp_ns = m.header.stamp_ns;
    imu_written_ns_ = imu_sub_.source_time_ns();
    imu_->gyro_B = m.gyro_B;
    imu_waiting_ = true;
    imu_wait_since_ns_ = steady_ns();
    control_sub_.poll();  // may answer already (on_control)
    if (imu_waiting_ && command_is_here()) answer_imu();
  }

  void answer_imu() {
    imu_waiting_ = false;
    const tabv_msgs_Imu& m = *imu_;
    rate_.tick(m.header.stamp_ns, imu_written_ns_);
    control_sub_.poll();
    speed_sub_.poll();
    // In lockstep with odometry latency L only the commands stamped up to t - L are owed by now (the
    // one for the state delivered with this IMU sample may or may not have come): a newer one waits
    // for the next sample, whichever thread was faster.
    apply_commands_up_to(m.header.stamp_ns - (lockstep_period_ns_ > 0 ? lockstep_latency_ns_ : 0));
    measurement_.t_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    measurement_.gyro_B_radps = {m.gyro_B.x, m.gyro_B.y, m.gyro_B.z};
    indi_.update(measurement_, &out_);
    cmd_->header.stamp_ns = m.header.stamp_ns;
    for (int i = 0; i < 4; ++i) cmd_->thrust_N[i] = out_.rotor_thrust_N[static_cast<size_t>(i)];
    cmd_pub_.publish(*cmd_);
    if (measurement_.t_s >= next_status_s_ - 1e-9) {
      next_status_s_ = measurement_.t_s + status_period_s_;
      const IndiStatus& s = out_.status;
      const bool ok = s.state == IndiState::kIndi || s.state == IndiState::kPassThrough;
      status_.publish(ok ? StatusLevel::kInfo : StatusLevel::kWarn,
                      std::string(ToString(s.state)) + (s.message[0] != '\0' ? std::string(": ") + s.message : ""),
                      {{"command_age_s", s.command_age_s},
                       {"tau_ext_x_Nm", s.tau_ext_B_Nm.x()},
                       {"tau_ext_y_Nm", s.tau_ext_B_Nm.y()},
                       {"tau_ext_z_Nm", s.tau_ext_B_Nm.z()},
                       {"safe_command_updates", static_cast<double>(s.safe_command_updates)},
                       {"commands_rejected", static_cast<double>(s.commands_rejected)},
                       {"rejected_control_cmd", rejected_control_cmd_.count()},
                       {"rejected_rotor_speed", rejected_rotor_speed_.count()},
                       {"rejected_imu", rejected_imu_.count()}});
    }
  }

  Context& ctx_;
  IndiComponentParams p_;
  model::VehicleParams vehicle_;
  IndiParams params_;
  double status_period_s_;
  int64_t lockstep_period_ns_;
  int64_t lockstep_timeout_ns_;
  int64_t lockstep_latency_ns_;
  Indi indi_;
  RateMonitor rate_;
  Publisher<tabv_msgs_RotorThrustCommand> cmd_pub_;
  StatusPublisher status_;
  Subscription control_sub_;
  Subscription speed_sub_;
  Subscription imu_sub_;
  Message<tabv_msgs_RotorThrustCommand> cmd_;
  Message<tabv_msgs_Imu> imu_;   // the sample being answered
  int64_t imu_written_ns_ = -1;  // when it was written (DDS source timestamp)
  bool imu_waiting_ = false;
  int64_t imu_wait_since_ns_ = 0;
  int64_t newest_command_ns_ = -1;
  int timeouts_ = 0;
  struct Pending {
    int64_t stamp_ns = 0;
    IndiCommand command;
  };
  static constexpr int kPending = 8;
  Pending pending_[kPending];
  int pending_count_ = 0;
  IndiMeasurement measurement_;
  IndiOutput out_;
  double next_status_s_ = 0.0;
  int rejected_logged_ = 0;
  model::InputLimits limits_;
  model::InputRejections rejected_control_cmd_;
  model::InputRejections rejected_rotor_speed_;
  model::InputRejections rejected_imu_;
};

}  // namespace tabv::indi

TABV_REGISTER_COMPONENT(tabv::indi::IndiComponent, "tabv::indi::IndiComponent")
