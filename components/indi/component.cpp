// The INDI component: a thin adapter over tabv::indi::Indi (paper Sec. V-B, eqs. 34-37).
//
// Ports
// | port             | dir | IDL type                       | rate               | QoS      |
// |------------------|-----|--------------------------------|--------------------|----------|
// | imu              | in  | tabv::msgs::Imu                | 1 kHz (drives it)  | reliable |
// | rotor_speed      | in  | tabv::msgs::RotorSpeeds        | 1 kHz              | reliable |
// | control_cmd      | in  | tabv::msgs::ControlCommand     | 200 Hz (NMPC)      | reliable |
// | rotor_thrust_cmd | out | tabv::msgs::RotorThrustCommand | one per IMU sample | reliable |
// | ~/status         | out | tabv::msgs::Status             | 10 Hz              | reliable |
//
// Each IMU sample produces one rotor command stamped with the IMU sample's time (the simulator's
// lockstep waits for exactly that stamp). Before using the sample the component polls the control
// command and rotor speed inputs, so it always acts on the newest of each whatever order the
// executor served them in (deterministic lockstep runs). Times are the message stamps.
#include <cstdio>
#include <string>

#include "tabv/indi/indi.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::indi {

class IndiComponent final : public Component {
 public:
  explicit IndiComponent(Context& ctx)
      : ctx_(ctx),
        vehicle_(model::load_vehicle_params(
            ctx.resolve_path(ctx.params().get("vehicle_file", "config/vehicle.yaml", {"", {}, {}, "vehicle params"})))),
        params_(ctx.params().load<IndiParams>()),
        status_period_s_(ctx.params().get("status_period_s", 0.1, {"s", 0.001, 3600.0, "status period"})),
        indi_(make_indi(vehicle_, params_)),
        cmd_pub_(ctx.advertise<tabv_msgs_RotorThrustCommand>("rotor_thrust_cmd")),
        status_(ctx) {
    set_string(cmd_->header.frame_id, "body");
    control_sub_ = ctx.subscribe<tabv_msgs_ControlCommand>(
        "control_cmd", QosProfile::reliable(), [this](const tabv_msgs_ControlCommand& m) { on_control(m); });
    speed_sub_ = ctx.subscribe<tabv_msgs_RotorSpeeds>(
        "rotor_speed", QosProfile::reliable(), [this](const tabv_msgs_RotorSpeeds& m) {
          for (int i = 0; i < 4; ++i) measurement_.rotor_speed_rpm[static_cast<size_t>(i)] = m.speed_rpm[i];
          measurement_.rotor_speed_stamp_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
        });
    ctx.subscribe<tabv_msgs_Imu>("imu", QosProfile::reliable(), [this](const tabv_msgs_Imu& m) { on_imu(m); });
  }

 private:
  static Indi make_indi(const model::VehicleParams& vehicle, const IndiParams& params) {
    std::string error;
    if (!params.IsValid(&error)) throw Error("INDI params: " + error);
    return Indi(vehicle, params);
  }

  void on_control(const tabv_msgs_ControlCommand& m) {
    IndiCommand c;
    c.thrust_N = m.thrust_N;
    c.torque_B_Nm = {m.torque_B.x, m.torque_B.y, m.torque_B.z};
    c.alpha_B_radps2 = {m.alpha_B.x, m.alpha_B.y, m.alpha_B.z};
    c.mode = m.mode == tabv_msgs_MODE_TERRESTRIAL ? model::Mode::kTerrestrial : model::Mode::kAerial;
    const CommandCheck check = indi_.set_command(c, static_cast<double>(m.header.stamp_ns) * 1e-9);
    if (check != CommandCheck::kAccepted && rejected_logged_++ < 10) {
      ctx_.log().warn("control command rejected: %s", ToString(check));
    }
  }

  void on_imu(const tabv_msgs_Imu& m) {
    control_sub_.poll();
    speed_sub_.poll();
    measurement_.t_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    measurement_.gyro_B_radps = {m.gyro_B.x, m.gyro_B.y, m.gyro_B.z};
    indi_.update(measurement_, &out_);
    cmd_->header.stamp_ns = m.header.stamp_ns;
    for (int i = 0; i < 4; ++i) cmd_->thrust_N[i] = out_.rotor_thrust_N[static_cast<size_t>(i)];
    cmd_pub_.publish(*cmd_);
    if (measurement_.t_s >= next_status_s_) {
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
                       {"commands_rejected", static_cast<double>(s.commands_rejected)}});
    }
  }

  Context& ctx_;
  model::VehicleParams vehicle_;
  IndiParams params_;
  double status_period_s_;
  Indi indi_;
  Publisher<tabv_msgs_RotorThrustCommand> cmd_pub_;
  StatusPublisher status_;
  Subscription control_sub_;
  Subscription speed_sub_;
  Message<tabv_msgs_RotorThrustCommand> cmd_;
  IndiMeasurement measurement_;
  IndiOutput out_;
  double next_status_s_ = 0.0;
  int rejected_logged_ = 0;
};

}  // namespace tabv::indi

TABV_REGISTER_COMPONENT(tabv::indi::IndiComponent, "tabv::indi::IndiComponent")
