// The cascaded baseline component: a thin adapter over tabv::baseline::CascadedController (the
// paper's previous controller, Sec. VI-B), a stand-in for the nmpc + indi pair in a graph.
//
// Ports
// | port             | dir | IDL type                       | rate                | QoS      |
// |------------------|-----|--------------------------------|---------------------|----------|
// | odom             | in  | tabv::msgs::Odometry           | 200 Hz (outer loop) | reliable |
// | imu              | in  | tabv::msgs::Imu                | 1 kHz (drives it)   | reliable |
// | trajectory       | in  | tabv::msgs::Trajectory         | on each new plan    | latched  |
// | rotor_thrust_cmd | out | tabv::msgs::RotorThrustCommand | one per IMU sample  | reliable |
// | ~/status         | out | tabv::msgs::Status             | status_period_s     | reliable |
//
// Each IMU sample is answered with one rotor command stamped with the sample's time (the simulator's
// lockstep waits for exactly that stamp). Before the inner loops run, the component polls the
// trajectory and odometry inputs, so the outer loop has seen every state up to the sample whatever
// order the executor served the inputs in (the simulator publishes a step's odometry before its IMU
// sample): the same seed gives the same run. The outer loop runs on each odometry sample with the
// reference at the sample's time; before a trajectory arrives it holds the first measured position.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "tabv/baseline/cascaded.hpp"
#include "tabv/model/msg_checks.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::baseline {

/// The component's params: its files and status period, then every CascadedParams field at the
/// same level (listed by `tabv params tabv_cascaded_component`).
struct CascadedComponentParams {
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  CascadedParams cascaded;
  double status_period_s = 0.1;
  double terrestrial_thrust_N = model::FlatnessParams{}.terrestrial_thrust_N;
  template <class V>
  void visit(V& v) {
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params file (model library format); empty: the paper's vehicle"});
    v("", cascaded, {});
    v("status_period_s", status_period_s, {"s", 0.001, 3600.0, "status period (sim time)"});
    v("terrestrial_thrust_N", terrestrial_thrust_N, {"N", 0.0, 100.0, "constant ground reference thrust"});
  }
};

class CascadedComponent final : public Component {
 public:
  using Params = CascadedComponentParams;

  explicit CascadedComponent(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<CascadedComponentParams>()),
        vehicle_(p_.vehicle_file.empty()
                     ? model::VehicleParams{}
                     : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"))),
        params_(checked(ctx, p_.cascaded)),
        status_period_s_(p_.status_period_s),
        controller_(vehicle_, params_),
        cmd_pub_(ctx.advertise<tabv_msgs_RotorThrustCommand>("rotor_thrust_cmd")),
        status_(ctx) {
    flatness_.terrestrial_thrust_N = p_.terrestrial_thrust_N;
    set_string(cmd_->header.frame_id, "body");
    SubscribeOptions optional;
    optional.required = false;  // without a plan the controller holds the first measured position
    trajectory_sub_ = ctx.subscribe<tabv_msgs_Trajectory>(
        "trajectory", QosProfile::latched(), [this](const tabv_msgs_Trajectory& m) { on_trajectory(m); }, optional);
    odom_sub_ = ctx.subscribe<tabv_msgs_Odometry>("odom", QosProfile::reliable(),
                                                  [this](const tabv_msgs_Odometry& m) { on_odometry(m); });
    imu_sub_ =
        ctx.subscribe<tabv_msgs_Imu>("imu", QosProfile::reliable(), [this](const tabv_msgs_Imu& m) { on_imu(m); });
  }

 private:
  static CascadedParams checked(Context& ctx, const CascadedParams& p) {
    std::string error;
    if (!p.IsValid(&error)) throw Error("component '" + ctx.name() + "': cascaded params: " + error);
    return p;
  }

  // A rejected sample: one status naming the topic and the field, and the counters.
  void reject(const char* topic, model::InputRejections* counter, const std::string& why) {
    if (!counter->add()) return;
    ctx_.log().warn("%s rejected: %s", topic, why.c_str());
    status_.publish(StatusLevel::kWarn, std::string(topic) + " rejected: " + why,
                    {{"rejected_trajectory", rejected_trajectory_.count()},
                     {"rejected_odom", rejected_odom_.count()},
                     {"rejected_imu", rejected_imu_.count()}});
  }

  void on_trajectory(const tabv_msgs_Trajectory& m) {
    // Latched: a late start gets an old plan, so only a stamp from the future is wrong.
    model::InputError bad = model::check_trajectory(m, limits_);
    if (!bad) bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_, false);
    if (bad) return reject("trajectory", &rejected_trajectory_, *bad);  // the plan in force stays
    try {
      trajectory_ = std::make_shared<const model::Trajectory>(model::trajectory_from_msg(m, vehicle_, flatness_));
      start_time_s_ = static_cast<double>(m.start_time_ns) * 1e-9;
      ctx_.log().info("trajectory %llu: %zu pieces, %.2f s", static_cast<unsigned long long>(m.id),
                      trajectory_->num_pieces(), trajectory_->duration_s());
    } catch (const std::exception& e) {
      reject("trajectory", &rejected_trajectory_, e.what());
    }
  }

  void on_odometry(const tabv_msgs_Odometry& m) {
    trajectory_sub_.poll();  // a plan that arrived with this state is used for it
    model::State x;
    model::Mode mode = model::Mode::kTerrestrial;
    // A bad state leaves the outer loop's last output in force (the inner loops run on).
    model::InputError bad = model::check_odometry(m, limits_);
    if (!bad) bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_);
    std::string why;
    if (!bad && !model::state_from_odometry(m, &x, &mode, &why)) bad = why;
    if (bad) return reject("odom", &rejected_odom_, *bad);
    CascadedOdometry o;
    o.t_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    o.p_W = x.segment<3>(model::kPos);
    o.q_WB = Eigen::Quaterniond(x(model::kQuat), x(model::kQuat + 1), x(model::kQuat + 2), x(model::kQuat + 3));
    o.v_W = x.segment<3>(model::kVel);
    o.w_B = x.segment<3>(model::kOmega);
    o.on_ground = mode == model::Mode::kTerrestrial;
    CascadedReference ref;
    if (trajectory_) {
      trajectory_->evaluate(o.t_s - start_time_s_, &sample_);
      ref = ReferenceFromSample(sample_);
    } else {
      // No plan yet: hold where the vehicle is (on the ground the thrust stays capped).
      if (!have_hold_) {
        hold_ = o.p_W;
        hold_psi_ = std::atan2(2.0 * (o.q_WB.w() * o.q_WB.z() + o.q_WB.x() * o.q_WB.y()),
                               1.0 - 2.0 * (o.q_WB.y() * o.q_WB.y() + o.q_WB.z() * o.q_WB.z()));
        have_hold_ = true;
      }
      ref.p_W = hold_;
      ref.psi_rad = hold_psi_;
      ref.mode = o.on_ground ? model::Mode::kTerrestrial : model::Mode::kAerial;
    }
    const auto start = std::chrono::steady_clock::now();
    controller_.update_outer(o, ref);
    solve_ms_ = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.t_s >= next_status_s_) {
      next_status_s_ = o.t_s + status_period_s_;
      status_.publish(StatusLevel::kInfo, trajectory_ ? "tracking" : "no trajectory: holding",
                      {{"solve_ms", solve_ms_},
                       {"mode", controller_.mode() == model::Mode::kTerrestrial ? 0.0 : 1.0},
                       {"mode_switches", static_cast<double>(controller_.mode_switches())},
                       {"vertical_thrust_N", controller_.vertical_thrust_N()},
                       {"rejected_trajectory", rejected_trajectory_.count()},
                       {"rejected_odom", rejected_odom_.count()},
                       {"rejected_imu", rejected_imu_.count()}});
    }
  }

  void on_imu(const tabv_msgs_Imu& m) {
    odom_sub_.poll();  // the outer loop first sees every state up to this sample
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), limits_)) {
      return reject("imu", &rejected_imu_, *bad);  // no time to answer at
    }
    if (model::InputError bad = model::check_imu(m, limits_)) {
      // Answered all the same (the simulator's lockstep waits for it) with the last rotor command.
      reject("imu", &rejected_imu_, *bad);
      cmd_->header.stamp_ns = m.header.stamp_ns;
      cmd_pub_.publish(*cmd_);
      return;
    }
    const double t = static_cast<double>(m.header.stamp_ns) * 1e-9;
    controller_.update_inner(Eigen::Vector3d(m.gyro_B.x, m.gyro_B.y, m.gyro_B.z), t, &out_);
    cmd_->header.stamp_ns = m.header.stamp_ns;
    for (int i = 0; i < 4; ++i) cmd_->thrust_N[i] = out_.rotor_thrust_N[static_cast<size_t>(i)];
    cmd_pub_.publish(*cmd_);
  }

  Context& ctx_;
  CascadedComponentParams p_;
  model::VehicleParams vehicle_;
  CascadedParams params_;
  model::FlatnessParams flatness_;
  double status_period_s_;
  CascadedController controller_;
  Publisher<tabv_msgs_RotorThrustCommand> cmd_pub_;
  StatusPublisher status_;
  Subscription trajectory_sub_;
  Subscription odom_sub_;
  Message<tabv_msgs_RotorThrustCommand> cmd_;
  std::shared_ptr<const model::Trajectory> trajectory_;
  double start_time_s_ = 0.0;
  model::TrajectorySample sample_;
  CascadedOutput out_;
  bool have_hold_ = false;
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();
  double hold_psi_ = 0.0;
  double solve_ms_ = 0.0;
  double next_status_s_ = 0.0;
  Subscription imu_sub_;
  model::InputLimits limits_;
  model::InputRejections rejected_trajectory_;
  model::InputRejections rejected_odom_;
  model::InputRejections rejected_imu_;
};

}  // namespace tabv::baseline

TABV_REGISTER_COMPONENT(tabv::baseline::CascadedComponent, "tabv::baseline::CascadedComponent")
