// The trajectory player: publishes a trajectory read from a file, as the planner would, when the
// graph is built (latched, so every subscriber gets it whenever it joins). The trajectory starts
// `start_delay_s` after the clock's time at that moment: on sim time that is t = start_delay_s, so
// runs are repeatable. A scripted mission for demos, tests and benchmarks.
//
// Ports
// | port       | dir | IDL type               | rate            | QoS     |
// |------------|-----|------------------------|-----------------|---------|
// | trajectory | out | tabv::msgs::Trajectory | once (latched)  | latched |
#include <string>

#include "tabv/mission/trajectory_file.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::mission {

struct TrajectoryPlayerParams {
  std::string trajectory_file;
  double start_delay_s = 0.5;
  template <class V>
  void visit(V& v) {
    v("trajectory_file", trajectory_file, {"", {}, {}, "trajectory YAML (mission README)", config::kRequired});
    v("start_delay_s", start_delay_s, {"s", 0.0, 3600.0, "delay before the first piece"});
  }
};

class TrajectoryPlayer final : public Component {
 public:
  using Params = TrajectoryPlayerParams;

  explicit TrajectoryPlayer(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<TrajectoryPlayerParams>()),
        file_(load(ctx.resolve_path(p_.trajectory_file, "trajectory_file"))),
        start_delay_s_(p_.start_delay_s),
        pub_(ctx.advertise<tabv_msgs_Trajectory>("trajectory", QosProfile::latched())) {
    // Validate the pieces now (a bad file fails the graph load, not the flight).
    model::Trajectory check(file_.pieces, file_.yaw_policy, file_.yaw_rad, model::VehicleParams());
    model::trajectory_to_msg(file_.pieces, file_.yaw_policy, file_.yaw_rad, &*msg_);
    set_string(msg_->header.frame_id, "world");
    const int64_t now = ctx_.clock().now_ns();  // 0 on a sim clock that has not started
    msg_->header.stamp_ns = now;
    msg_->id = 1;
    msg_->start_time_ns = now + static_cast<int64_t>(start_delay_s_ * 1e9);
    std::string error;
    if (!pub_.publish(*msg_, &error)) throw Error("cannot publish the trajectory: " + error);
    ctx.log().info("published %u pieces starting at %.3f s", msg_->pieces._length, msg_->start_time_ns * 1e-9);
  }

 private:
  static TrajectoryFile load(const std::string& path) {
    if (path.empty()) throw Error("param 'trajectory_file' is required");
    try {
      return load_trajectory_file(path);
    } catch (const std::exception& e) {
      throw Error(e.what());
    }
  }

  Context& ctx_;
  TrajectoryPlayerParams p_;
  TrajectoryFile file_;
  double start_delay_s_;
  Publisher<tabv_msgs_Trajectory> pub_;
  Message<tabv_msgs_Trajectory> msg_;
};

}  // namespace tabv::mission

TABV_REGISTER_COMPONENT(tabv::mission::TrajectoryPlayer, "tabv::mission::TrajectoryPlayer")
