// The simulator component: a thin adapter from tabv::sim::Simulator to DDS topics, and the owner of
// simulated time.
//
// Ports
// | port             | dir | IDL type                       | rate                 | QoS      |
// |------------------|-----|--------------------------------|----------------------|----------|
// | rotor_thrust_cmd | in  | tabv::msgs::RotorThrustCommand | 1 kHz (INDI)         | reliable |
// | control_cmd      | in  | tabv::msgs::ControlCommand     | odometry rate (NMPC) | reliable |
// | odom             | out | tabv::msgs::Odometry           | odometry.rate_hz 200 | reliable |
// | imu              | out | tabv::msgs::Imu                | imu.rate_hz 1000     | reliable |
// | rotor_speed      | out | tabv::msgs::RotorSpeeds        | rotor_speed 1000     | reliable |
// | cloud            | out | tabv::msgs::PointCloud         | depth.rate_hz 15     | reliable |
// | /clock           | out | tabv::msgs::Clock              | every physics step   | reliable |
// | ~/ground_truth   | out | tabv::msgs::Odometry           | with odom, no noise  | reliable |
// | ~/status         | out | tabv::msgs::Status             | 1 Hz sim + events    | reliable |
//
// ~/ground_truth is the true state at the time of its publication (stamped so), also when
// odometry has latency (sim param realistic.latency: then `odom` is older).
//
// Frames: odometry p_W, q_WB, v_W in the world frame W (z up), w_B in the body frame; IMU in B;
// the cloud in W (or the camera optical frame, sim param depth.points_in_world_frame).
//
// Lockstep (param `lockstep`, default on): after each physics step the component publishes what the
// step produced and waits until the controllers have answered that tick: a rotor thrust command
// stamped with the IMU sample's time and, when `wait_control_command` is set, a control command
// stamped with the odometry sample's time. Only then does it step again, so a closed loop runs as
// fast as the computation allows and is repeatable. A missing answer is waited for at most
// `lockstep_timeout_s` of wall time; then the step goes ahead with the last command, and the run has
// failed: the first timeout is reported to the runtime (Context::fail_run: `tabv run` stops and
// exits with status 1), the status turns to level error and counts them (`lockstep_timeouts`, which
// the benchmark harnesses read and report).
// In navigation graphs it also waits for the mapping's ack of each cloud (`wait_mapping`) and for the
// planner's and mission's ack of each check (`wait_planner`, `wait_mission`). The map matters only
// at those checks, so with either of the latter a cloud's ack is awaited only before the step to
// the next check tick or to the next depth frame: the mapping inserts the cloud while the physics
// and the controllers run on, and every check still sees the same map.
// A mapping, planner or mission whose process ends (no publisher of its ack topic matched) is not
// waited for until its first ack after it is back (Acker, track()); the drop_*_fraction faults leave
// seeded shares of the clouds, IMU and rotor-speed samples unpublished, and no answer is awaited for
// a dropped one.
// The depth frames are rendered on a thread of the component's own (Simulator::set_depth_deferred):
// the ray casting (about 2 ms a frame) runs beside the next steps instead of holding the step that
// is due the frame, and the cloud goes out when it is done (in order, one at a time: the same
// clouds). The lockstep's wait for the mapping's ack of a cloud also waits for its rendering.
// With `tabv run --realtime` simulated time is also held back to the wall clock. Before the first
// step the component waits `startup_wait_s` (wall) for discovery and latched data to settle, so that
// the same seed gives the same run.
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "tabv/model/msg_checks.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"
#include "tabv/sim/random.hpp"
#include "tabv/sim/simulator.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::sim {

struct SimComponentParams {
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  std::string sim_file;      ///< SimParams YAML; empty: defaults
  std::string plant;         ///< "ideal" or "realistic" replaces the sim file's plant; empty: the file's
  std::string world_file;    ///< world YAML; empty: flat ground only
  double start_x_m = 0.0;
  double start_y_m = 0.0;
  double start_z_m = 0.0;  ///< > 0 with start_hovering: start in the air
  double start_yaw_rad = 0.0;
  bool start_hovering = false;
  bool lockstep = true;
  double lockstep_timeout_s = 0.05;
  bool wait_control_command = false;
  bool wait_mapping = false;
  bool wait_planner = false;
  bool wait_mission = false;
  double planner_period_s = 0.1;
  double startup_wait_s = 0.3;
  double status_period_s = 1.0;
  Eigen::Vector3d disturbance_torque_B_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_force_W_N = Eigen::Vector3d::Zero();
  double disturbance_start_s = 0.0;
  // Fault injection: these fractions of the sensor samples are not published (seeded draws).
  double drop_cloud_fraction = 0.0;
  double drop_imu_fraction = 0.0;
  double drop_rotor_speed_fraction = 0.0;
  template <class V>
  void visit(V& v) {
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params file (model library format); empty: the paper's vehicle"});
    v("sim_file", sim_file, {"", {}, {}, "simulator parameters; empty: defaults"});
    v("plant", plant, {"", {}, {}, "ideal or realistic: replaces sim_file's plant profile; empty: the file's"});
    v("world_file", world_file, {"", {}, {}, "world description; empty: flat ground"});
    v("start_x_m", start_x_m, {"m", -1e4, 1e4, ""});
    v("start_y_m", start_y_m, {"m", -1e4, 1e4, ""});
    v("start_z_m", start_z_m, {"m", 0.0, 1e3, "height of the body origin when hovering"});
    v("start_yaw_rad", start_yaw_rad, {"rad", -10.0, 10.0, ""});
    v("start_hovering", start_hovering, {"", {}, {}, "start hovering at start_z_m (else on the ground)"});
    v("lockstep", lockstep, {"", {}, {}, "wait for the controllers' answer to every tick"});
    v("lockstep_timeout_s", lockstep_timeout_s, {"s", 1e-4, 10.0, "longest wait for an answer (wall time)"});
    v("wait_control_command", wait_control_command, {"", {}, {}, "lockstep also on control_cmd (NMPC)"});
    v("wait_mapping", wait_mapping,
      {"",
       {},
       {},
       "lockstep also on mapping_ack: each cloud's ack before the next step (with wait_planner or "
       "wait_mission: before the next check tick or depth frame)"});
    v("wait_planner", wait_planner,
      {"", {}, {}, "lockstep also on planner_ack every planner_period_s: planning takes no sim time"});
    v("wait_mission", wait_mission,
      {"", {}, {}, "lockstep also on mission_ack every planner_period_s: goals change at repeatable times"});
    v("planner_period_s", planner_period_s, {"s", 0.005, 10.0, "odometry period the planner answers (its check rate)"});
    v("startup_wait_s", startup_wait_s,
      {"s", 0.0, 60.0, "wall time to let discovery and latched data settle before the first step"});
    v("status_period_s", status_period_s, {"s", 0.01, 3600.0, "status topic period (sim time)"});
    v("disturbance_torque_B_Nm", disturbance_torque_B_Nm, {"N m", -100.0, 100.0, "constant torque in B"});
    v("disturbance_force_W_N", disturbance_force_W_N, {"N", -1000.0, 1000.0, "constant force in W"});
    v("disturbance_start_s", disturbance_start_s, {"s", 0.0, 1e6, "when the disturbance starts"});
    v("drop_cloud_fraction", drop_cloud_fraction,
      {"", 0.0, 0.9, "fault injection: fraction of depth clouds not published (seeded)"});
    v("drop_imu_fraction", drop_imu_fraction,
      {"", 0.0, 0.9, "fault injection: fraction of IMU samples not published (seeded)"});
    v("drop_rotor_speed_fraction", drop_rotor_speed_fraction,
      {"", 0.0, 0.9, "fault injection: fraction of rotor-speed samples not published (seeded)"});
  }
};

namespace {

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

class SimComponent final : public Component {
 public:
  using Params = SimComponentParams;  // what `tabv params` lists

  explicit SimComponent(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<SimComponentParams>()),
        odom_pub_(ctx.advertise<tabv_msgs_Odometry>("odom")),
        imu_pub_(ctx.advertise<tabv_msgs_Imu>("imu")),
        speed_pub_(ctx.advertise<tabv_msgs_RotorSpeeds>("rotor_speed")),
        cloud_pub_(
            ctx.advertise<tabv_msgs_PointCloud>("cloud", QosProfile{Reliability::kReliable, Durability::kVolatile, 2})),
        clock_pub_(ctx.advertise<tabv_msgs_Clock>("/clock")),
        // Evaluation topic: deep history so that a recorder falling behind loses nothing.
        truth_pub_(ctx.advertise<tabv_msgs_Odometry>("~/ground_truth",
                                                     QosProfile{Reliability::kReliable, Durability::kVolatile, 2000})),
        status_(ctx) {
    const model::VehicleParams vehicle =
        p_.vehicle_file.empty() ? model::VehicleParams{}
                                : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"));
    SimParams sim_params =
        p_.sim_file.empty() ? SimParams{} : load_sim_params(ctx.resolve_path(p_.sim_file, "sim_file"));
    if (!p_.plant.empty()) {
      const std::optional<PlantProfile> plant = plant_from_name(p_.plant);
      if (!plant) {
        throw Error("component '" + ctx.name() + "': param plant: '" + p_.plant + "' is not ideal, realistic or empty");
      }
      sim_params.plant = *plant;
    }
    World world =
        p_.world_file.empty() ? World() : load_world(ctx.resolve_path(p_.world_file, "world_file"), ctx.seed());
    const InitialState initial =
        p_.start_hovering ? InitialState::hovering(vehicle, Eigen::Vector3d(p_.start_x_m, p_.start_y_m, p_.start_z_m),
                                                   p_.start_yaw_rad)
                          : InitialState::on_ground(vehicle, p_.start_x_m, p_.start_y_m, p_.start_yaw_rad);
    try {
      sim_ = std::make_unique<Simulator>(vehicle, sim_params, std::move(world), ctx.seed(), initial);
    } catch (const std::exception& e) {
      throw Error(std::string("cannot build the simulator: ") + e.what());
    }
    ExternalDisturbance d;
    d.torque_B_Nm.offset = p_.disturbance_torque_B_Nm;
    d.torque_B_Nm.start_s = p_.disturbance_start_s;
    d.force_W_N.offset = p_.disturbance_force_W_N;
    d.force_W_N.start_s = p_.disturbance_start_s;
    sim_->set_external_disturbance(d);

    set_string(odom_->header.frame_id, "world");
    set_string(imu_->header.frame_id, "body");
    set_string(speed_->header.frame_id, "body");
    set_string(cloud_->header.frame_id, sim_params.depth.points_in_world_frame ? "world" : "camera");

    SubscribeOptions optional;
    optional.required = false;  // the simulator also runs alone (it then holds the last command)
    command_sub_ = ctx.subscribe<tabv_msgs_RotorThrustCommand>(
        "rotor_thrust_cmd", QosProfile::reliable(), [this](const tabv_msgs_RotorThrustCommand& m) { on_command(m); },
        optional);
    control_sub_ = ctx.subscribe<tabv_msgs_ControlCommand>(
        "control_cmd", QosProfile::reliable(),
        [this](const tabv_msgs_ControlCommand& m) {
          if (from_the_future("control_cmd", m.header.stamp_ns)) return;
          last_control_stamp_ns_ = std::max(last_control_stamp_ns_, m.header.stamp_ns);
          if (started_) run();
        },
        optional);
    // Lockstep with the mapping and the planner (navigation graphs): their acks carry the stamp of
    // the cloud or odometry sample they have processed (tabv::msgs::Clock).
    mapping_ack_sub_ = ctx.subscribe<tabv_msgs_Clock>(
        "mapping_ack", QosProfile::reliable(),
        [this](const tabv_msgs_Clock& m) {
          if (from_the_future("mapping_ack", m.now_ns)) return;
          last_mapping_ack_ns_ = std::max(last_mapping_ack_ns_, m.now_ns);
          if (started_) run();
        },
        optional);
    planner_ack_sub_ = ctx.subscribe<tabv_msgs_Clock>(
        "planner_ack", QosProfile::reliable(),
        [this](const tabv_msgs_Clock& m) {
          if (from_the_future("planner_ack", m.now_ns)) return;
          last_planner_ack_ns_ = std::max(last_planner_ack_ns_, m.now_ns);
          if (started_) run();
        },
        optional);
    mission_ack_sub_ = ctx.subscribe<tabv_msgs_Clock>(
        "mission_ack", QosProfile::reliable(),
        [this](const tabv_msgs_Clock& m) {
          if (from_the_future("mission_ack", m.now_ns)) return;
          last_mission_ack_ns_ = std::max(last_mission_ack_ns_, m.now_ns);
          if (started_) run();
        },
        optional);
    planner_period_ns_ = static_cast<int64_t>(std::llround(p_.planner_period_s * 1e9));
    dt_ns_ = static_cast<int64_t>(std::llround(sim_->timestep_s() * 1e9));
    // In lockstep the answers drive the stepping; the pump only starts it and notices a lockstep
    // timeout, so it need not wake the executor every millisecond (a free or paced simulator needs it).
    ctx.add_wall_timer(p_.lockstep && !ctx.realtime() ? 0.01 : 0.001, [this] { pump(); });
    if (sim_params.depth.enabled) {  // last: nothing may throw once the thread runs
      sim_->set_depth_deferred(true);
      render_thread_ = std::thread([this] { render_loop(); });
    }
  }

  ~SimComponent() override {
    if (!render_thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(render_mutex_);
      render_stop_ = true;
    }
    render_cv_.notify_all();
    render_thread_.join();
  }

 private:
  // Hands the depth frame a step is due to the render thread, once it has finished the last one.
  void request_render(const DepthRequest& request) {
    std::unique_lock<std::mutex> lock(render_mutex_);
    render_cv_.wait(lock, [this] { return !render_busy_; });
    render_request_ = request;
    render_busy_ = true;
    lock.unlock();
    render_cv_.notify_all();
  }

  // The render thread: renders each requested frame (Simulator::render_depth touches only the
  // camera and the world, which steps leave alone) and publishes its cloud.
  void render_loop() {
    std::unique_lock<std::mutex> lock(render_mutex_);
    for (;;) {
      render_cv_.wait(lock, [this] { return render_busy_ || render_stop_; });
      if (render_stop_) return;
      const DepthRequest request = render_request_;
      lock.unlock();
      sim_->render_depth(request, &render_frame_);
      cloud_->header.stamp_ns = render_frame_.stamp_ns;
      cloud_->width = static_cast<uint32_t>(render_frame_.width);
      cloud_->height = static_cast<uint32_t>(render_frame_.height);
      borrow_sequence(cloud_->xyz, render_frame_.xyz.data(), render_frame_.xyz.size());
      cloud_pub_.publish(*cloud_);
      lock.lock();
      render_busy_ = false;
      render_cv_.notify_all();
    }
  }

  void on_command(const tabv_msgs_RotorThrustCommand& m) {
    if (!started_) return;                                   // nothing was published yet: an early command has no tick
    if (m.header.stamp_ns < last_command_stamp_ns_) return;  // older than the one in force
    if (from_the_future("rotor_thrust_cmd", m.header.stamp_ns)) return;
    // An absurd magnitude (beyond InputLimits::max_rotor_thrust_N, 100 N: no rotor of this vehicle
    // class, a broken sender) is rejected and the last good command stays; the Simulator clamps a
    // command a little outside the vehicle's range. Either way the stamp answers the tick.
    if (model::InputError bad = model::check_rotor_thrust_command(m, limits_)) {
      if (rejected_commands_.add()) {
        ctx_.log().warn("rotor_thrust_cmd rejected: %s", bad->c_str());
        status_.publish(StatusLevel::kWarn, "rotor_thrust_cmd rejected: " + *bad,
                        {{"rejected_commands", rejected_commands_.count()}});
      }
      last_command_stamp_ns_ = std::max(last_command_stamp_ns_, m.header.stamp_ns);
      run();
      return;
    }
    const std::array<double, 4> t{m.thrust_N[0], m.thrust_N[1], m.thrust_N[2], m.thrust_N[3]};
    const CommandResult r = sim_->set_rotor_thrust_command(t);
    if (r.status != CommandStatus::kAccepted) {
      ++bad_commands_;
      if (bad_commands_ < 10 || bad_commands_ % 1000 == 0) {
        ctx_.log().warn("rotor command %s: %s", to_string(r.status), r.c_str());
        status_.publish(StatusLevel::kWarn, std::string("rotor command ") + to_string(r.status) + ": " + r.c_str(),
                        {{"bad_commands", static_cast<double>(bad_commands_)}});
      }
    }
    last_command_stamp_ns_ = std::max(last_command_stamp_ns_, m.header.stamp_ns);
    run();
  }

  // On sim time (the simulator's own, so every stamp of the graph is on it), an answer stamped after
  // the simulator's time answers nothing it has published: it is rejected (with a warn status
  // naming the topic, counted in rejected_stamps), or it would release the lockstep's waits for
  // ticks not yet reached. The simulator's time is set on this thread.
  bool from_the_future(const char* topic, int64_t stamp_ns) {
    if (ctx_.clock().type() != ClockType::kSim) return false;
    const int64_t now_ns = sim_->time_ns();
    if (stamp_ns <= now_ns) return false;
    if (rejected_stamps_.add()) {
      char text[200];
      std::snprintf(text, sizeof text, "%s rejected: header stamp %.6f s is ahead of the simulator's time %.6f s",
                    topic, static_cast<double>(stamp_ns) * 1e-9, static_cast<double>(now_ns) * 1e-9);
      ctx_.log().warn("%s", text);
      status_.publish(StatusLevel::kWarn, text, {{"rejected_stamps", rejected_stamps_.count()}});
    }
    return true;
  }

  // Fault injection (drop_*_fraction): whether this sample is not published. One stream per topic,
  // so that dropping one topic does not change which samples of another are dropped.
  struct Drop {
    Rng rng;
    double fraction;
    int64_t count = 0;
  };
  static bool dropped(Drop* d) {
    if (d->fraction <= 0.0 || d->rng.uniform() >= d->fraction) return false;
    ++d->count;
    return true;
  }

  // A component whose ack the lockstep awaits (mapping, planner, mission) that has left the graph
  // (its process ended: no publisher of the ack topic is matched any more) is not waited for, so
  // that the vehicle's own loop goes on and its controllers can stop it safely. It is awaited again
  // from its first ack after it left: a new process may match the ack topic before it receives the
  // samples it answers, and waiting for an answer to a sample it never saw would time out. Only
  // after the start: before it, started() waits for every one of them.
  struct Acker {
    const char* name;
    bool seen = false;  ///< matched once (one that never connected has not "left")
    bool gone = false;
    int64_t left_ns = -1;
  };
  // Follows the acker's presence; called on every answered(), waited for or not, so that each
  // departure and return is seen (and left_ns is that of the last departure).
  void track(Subscription& ack, int64_t last_ack_ns, Acker* a) {
    const bool matched = ack.matched() > 0;
    a->seen = a->seen || matched;
    const char* event = nullptr;
    if (!a->gone && a->seen && !matched) {
      a->gone = true;
      a->left_ns = sim_->time_ns();
      event = "left the graph: the lockstep no longer waits for it";
    } else if (a->gone && matched && last_ack_ns > a->left_ns) {
      a->gone = false;
      event = "is back: the lockstep waits for it again";
    }
    if (event != nullptr) {
      const std::string text = std::string(a->name) + " " + event;
      ctx_.log().warn("%s", text.c_str());
      status_.publish(StatusLevel::kWarn, text, {{"time_s", sim_->time_s()}});
    }
  }

  bool answered() {
    if (!p_.lockstep) return true;
    if (p_.wait_control_command && expect_control_ns_ >= 0) control_sub_.poll();
    const bool rotor_ok = expect_rotor_ns_ < 0 || last_command_stamp_ns_ >= expect_rotor_ns_;
    const bool control_ok =
        !p_.wait_control_command || expect_control_ns_ < 0 || last_control_stamp_ns_ >= expect_control_ns_;
    if (p_.wait_mapping && expect_mapping_ns_ >= 0) mapping_ack_sub_.poll();
    if (p_.wait_planner && expect_planner_ns_ >= 0) planner_ack_sub_.poll();
    if (p_.wait_mission && expect_planner_ns_ >= 0) mission_ack_sub_.poll();
    if (p_.wait_mapping) track(mapping_ack_sub_, last_mapping_ack_ns_, &mapping_acker_);
    if (p_.wait_planner) track(planner_ack_sub_, last_planner_ack_ns_, &planner_acker_);
    if (p_.wait_mission) track(mission_ack_sub_, last_mission_ack_ns_, &mission_acker_);
    // An ack owed by a mapping that is gone: a new process will not know the cloud.
    if (mapping_acker_.gone) expect_mapping_ns_ = -1;
    const bool mapping_ok =
        !p_.wait_mapping || expect_mapping_ns_ < 0 || last_mapping_ack_ns_ >= expect_mapping_ns_ || !mapping_ack_due();
    const bool planner_ok =
        !p_.wait_planner || expect_planner_ns_ < 0 || last_planner_ack_ns_ >= expect_planner_ns_ || planner_acker_.gone;
    const bool mission_ok =
        !p_.wait_mission || expect_planner_ns_ < 0 || last_mission_ack_ns_ >= expect_planner_ns_ || mission_acker_.gone;
    return rotor_ok && control_ok && mapping_ok && planner_ok && mission_ok;
  }

  // Whether the mapping's ack of the cloud in expect_mapping_ns_ must be in before the next step.
  // With the planner's and mission's checks in lockstep the map is used only at them (the planner
  // takes the newest map at each check; the mapping's output depends on the cloud stamps alone), so
  // the ack can wait until the step to the next check tick, or to the next depth frame (one cloud
  // at a time in the mapping: its inputs never overflow). At a check tick itself it is due at once,
  // as without the overlap. Without those checks: before the next step.
  bool mapping_ack_due() const {
    if (!(p_.wait_planner || p_.wait_mission) || planner_period_ns_ <= 0) return true;
    const int64_t now = sim_->time_ns();
    const int64_t next = now + dt_ns_;
    return now % planner_period_ns_ == 0 || next % planner_period_ns_ == 0 || next >= sim_->next_depth_ns();
  }

  // Steps while nothing is awaited, up to a bound per call so that callbacks keep flowing.
  // answered() polls the ack readers, whose callbacks call run() again: that inner call returns at
  // once (the loop here re-checks), else it would step and this loop would then step once more
  // without the controllers' answer to the inner step (runs with the same seed would differ).
  void run() {
    if (in_run_) return;
    in_run_ = true;
    struct Reset {
      bool* flag;
      ~Reset() { *flag = false; }
    } reset{&in_run_};
    for (int i = 0; i < 500; ++i) {
      if (!answered()) {
        if (steady_ns() - waiting_since_ns_ < static_cast<int64_t>(p_.lockstep_timeout_s * 1e9)) return;
        ++timeouts_;
        if (timeouts_ == 1) {
          char text[160];
          std::snprintf(text, sizeof text, "lockstep timeout: no answer for tick %.3f s within %.0f ms", sim_->time_s(),
                        p_.lockstep_timeout_s * 1e3);
          ctx_.fail_run(text);
        }
        if (timeouts_ > 1 && (timeouts_ < 10 || timeouts_ % 1000 == 0)) {  // the first one: fail_run's error
          ctx_.log().warn("lockstep: no answer for tick %.3f s within %.0f ms; stepping with the last command",
                          sim_->time_s(), p_.lockstep_timeout_s * 1e3);
        }
      }
      if (ctx_.realtime()) {
        if (wall_start_ns_ < 0) wall_start_ns_ = steady_ns();
        if (sim_->time_ns() > steady_ns() - wall_start_ns_) return;  // ahead of the wall clock
      }
      step();
    }
  }

  // Before the first step: wait startup_wait_s of wall time (discovery, latched trajectories) and,
  // in lockstep, until the controllers' commands are connected (bounded by 10 startup waits).
  bool started() {
    if (started_) return true;
    if (first_pump_ns_ < 0) first_pump_ns_ = steady_ns();
    const int64_t waited = steady_ns() - first_pump_ns_;
    const auto wait_ns = static_cast<int64_t>(p_.startup_wait_s * 1e9);
    if (waited < wait_ns) return false;
    const bool connected =
        !p_.lockstep ||
        (command_sub_.matched() > 0 && (!p_.wait_control_command || control_sub_.matched() > 0) &&
         (!p_.wait_mapping || mapping_ack_sub_.matched() > 0) && (!p_.wait_planner || planner_ack_sub_.matched() > 0) &&
         (!p_.wait_mission || mission_ack_sub_.matched() > 0));
    if (!connected && waited < 10 * wait_ns + 1'000'000'000) return false;
    if (!connected) ctx_.log().warn("lockstep: no controller connected; stepping on timeouts");
    started_ = true;
    return true;
  }

  void pump() {
    if (started()) run();
  }

  void step() {
    const StepOutputs& out = sim_->step();
    const int64_t now = sim_->time_ns();
    clock_msg_.now_ns = now;
    clock_pub_.publish(clock_msg_);
    expect_rotor_ns_ = -1;
    expect_control_ns_ = -1;
    expect_planner_ns_ = -1;  // expect_mapping_ns_ stays until acknowledged (mapping_ack_due)
    if (out.rotor_speeds && !dropped(&drop_rotor_speed_)) {
      const RotorSpeedSample& s = sim_->rotor_speeds();
      speed_->header.stamp_ns = s.stamp_ns;
      for (int i = 0; i < 4; ++i) speed_->speed_rpm[i] = s.speed_rpm[static_cast<size_t>(i)];
      speed_pub_.publish(*speed_);
    }
    if (out.odometry) {
      const OdometrySample& s = sim_->odometry();
      odom_->header.stamp_ns = s.stamp_ns;
      odom_->p_W = {s.p_W.x(), s.p_W.y(), s.p_W.z()};
      odom_->q_WB = {s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()};
      odom_->v_W = {s.v_W.x(), s.v_W.y(), s.v_W.z()};
      odom_->w_B = {s.w_B.x(), s.w_B.y(), s.w_B.z()};
      odom_->mode = s.on_ground ? tabv_msgs_MODE_TERRESTRIAL : tabv_msgs_MODE_AERIAL;
      odom_pub_.publish(*odom_);
      expect_control_ns_ = s.stamp_ns;
      if (pending_mapping_ns_ >= 0 && pending_mapping_ns_ < s.stamp_ns) {
        expect_mapping_ns_ = pending_mapping_ns_;
        pending_mapping_ns_ = -1;
      }
      if ((p_.wait_planner || p_.wait_mission) && planner_period_ns_ > 0 && s.stamp_ns % planner_period_ns_ == 0) {
        expect_planner_ns_ = s.stamp_ns;
      }
      // The true state now, for evaluation (slip, bounce, tracking error), stamped with its own
      // time: with odometry latency the sample above is older.
      const TrueState& t = sim_->true_state();
      odom_->header.stamp_ns = t.time_ns;
      odom_->p_W = {t.p_W.x(), t.p_W.y(), t.p_W.z()};
      odom_->q_WB = {t.q_WB.w(), t.q_WB.x(), t.q_WB.y(), t.q_WB.z()};
      odom_->v_W = {t.v_W.x(), t.v_W.y(), t.v_W.z()};
      odom_->w_B = {t.w_B.x(), t.w_B.y(), t.w_B.z()};
      odom_->mode = t.on_ground ? tabv_msgs_MODE_TERRESTRIAL : tabv_msgs_MODE_AERIAL;
      truth_pub_.publish(*odom_);
    }
    if (out.depth && !dropped(&drop_cloud_)) {
      request_render(sim_->depth_request());  // the render thread publishes the cloud
      // The mapping inserts a cloud once the pose after it has arrived: its ack is owed from the
      // next odometry sample on (above), not now.
      if (p_.wait_mapping) pending_mapping_ns_ = sim_->depth_request().stamp_ns;
    }
    // IMU last: it triggers the INDI step, which must find this step's rotor speeds already there.
    if (out.imu && !dropped(&drop_imu_)) {  // a dropped sample is not answered: no rotor command awaited
      const ImuSample& s = sim_->imu();
      imu_->header.stamp_ns = s.stamp_ns;
      imu_->gyro_B = {s.gyro_B.x(), s.gyro_B.y(), s.gyro_B.z()};
      imu_->accel_B = {s.accel_B.x(), s.accel_B.y(), s.accel_B.z()};
      imu_pub_.publish(*imu_);
      expect_rotor_ns_ = s.stamp_ns;
    }
    if (out.new_collisions > 0) report_collisions(out.new_collisions);
    if (now >= next_status_ns_) {
      next_status_ns_ = now + static_cast<int64_t>(p_.status_period_s * 1e9);
      const auto& st = sim_->true_state();
      const std::string message = !sim_->physics_status().ok ? sim_->physics_status().message
                                  : timeouts_ > 0 ? std::to_string(timeouts_) + " lockstep timeout(s): the run failed"
                                                  : std::string("ok");
      status_.publish(timeouts_ > 0 ? StatusLevel::kError : StatusLevel::kInfo, message,
                      {{"time_s", sim_->time_s()},
                       {"collisions", static_cast<double>(sim_->collisions().size())},
                       {"lockstep_timeouts", static_cast<double>(timeouts_)},
                       {"bad_commands", static_cast<double>(bad_commands_)},
                       {"on_ground", st.on_ground ? 1.0 : 0.0},
                       {"physics_warnings", static_cast<double>(sim_->physics_status().warnings)},
                       {"dropped_clouds", static_cast<double>(drop_cloud_.count)},
                       {"dropped_imu", static_cast<double>(drop_imu_.count)},
                       {"dropped_rotor_speeds", static_cast<double>(drop_rotor_speed_.count)}});
    }
    waiting_since_ns_ = steady_ns();
  }

  void report_collisions(int n) {
    const auto& all = sim_->collisions();
    for (size_t i = all.size() - static_cast<size_t>(n); i < all.size(); ++i) {
      const CollisionEvent& c = all[i];
      char text[256];
      std::snprintf(text, sizeof text, "collision: %s with %s %d at (%.2f, %.2f, %.2f) m, t = %.3f s", c.vehicle_part,
                    c.obstacle_index == RayHit::kGround ? "the ground" : "obstacle", c.obstacle_index, c.contact_W.x(),
                    c.contact_W.y(), c.contact_W.z(), static_cast<double>(c.time_ns) * 1e-9);
      ctx_.log().warn("%s", text);
      status_.publish(StatusLevel::kWarn, text,
                      {{"time_s", static_cast<double>(c.time_ns) * 1e-9},
                       {"x_m", c.contact_W.x()},
                       {"y_m", c.contact_W.y()},
                       {"z_m", c.contact_W.z()},
                       {"obstacle", static_cast<double>(c.obstacle_index)}});
    }
  }

  Context& ctx_;
  SimComponentParams p_;
  std::unique_ptr<Simulator> sim_;
  Publisher<tabv_msgs_Odometry> odom_pub_;
  Publisher<tabv_msgs_Imu> imu_pub_;
  Publisher<tabv_msgs_RotorSpeeds> speed_pub_;
  Publisher<tabv_msgs_PointCloud> cloud_pub_;
  Publisher<tabv_msgs_Clock> clock_pub_;
  Publisher<tabv_msgs_Odometry> truth_pub_;
  StatusPublisher status_;
  Subscription command_sub_;
  Subscription control_sub_;
  Subscription mapping_ack_sub_;
  Subscription planner_ack_sub_;
  Subscription mission_ack_sub_;
  int64_t last_mission_ack_ns_ = -1;
  int64_t last_mapping_ack_ns_ = -1;
  int64_t last_planner_ack_ns_ = -1;
  int64_t expect_mapping_ns_ = -1;   ///< newest cloud owed a mapping ack (its pose is out)
  int64_t pending_mapping_ns_ = -1;  ///< cloud published, the odometry after it not yet
  int64_t dt_ns_ = 0;
  int64_t expect_planner_ns_ = -1;
  int64_t planner_period_ns_ = 0;
  bool started_ = false;
  int64_t first_pump_ns_ = -1;
  Message<tabv_msgs_Odometry> odom_;
  Message<tabv_msgs_Imu> imu_;
  Message<tabv_msgs_RotorSpeeds> speed_;
  Message<tabv_msgs_PointCloud> cloud_;  ///< the render thread's, as are render_frame_
  DepthFrame render_frame_;
  std::thread render_thread_;
  std::mutex render_mutex_;
  std::condition_variable render_cv_;
  DepthRequest render_request_;  ///< under render_mutex_
  bool render_busy_ = false;     ///< a request is being rendered (under render_mutex_)
  bool render_stop_ = false;
  tabv_msgs_Clock clock_msg_{};
  int64_t last_command_stamp_ns_ = -1;
  int64_t last_control_stamp_ns_ = -1;
  int64_t expect_rotor_ns_ = -1;
  int64_t expect_control_ns_ = -1;
  int64_t waiting_since_ns_ = 0;
  bool in_run_ = false;  ///< inside run() (see there)
  Acker mapping_acker_{"mapping (mapping_ack)"}, planner_acker_{"planner (planner_ack)"},
      mission_acker_{"mission (mission_ack)"};  ///< see track()
  int64_t wall_start_ns_ = -1;
  int64_t next_status_ns_ = 0;
  int64_t timeouts_ = 0;
  int64_t bad_commands_ = 0;
  model::InputRejections rejected_stamps_;    ///< answers stamped after the simulator's time (from_the_future)
  model::InputRejections rejected_commands_;  ///< rotor commands of absurd magnitude (check_rotor_thrust_command)
  model::InputLimits limits_;
  // Random streams of the drops (random.hpp's table).
  Drop drop_cloud_{Rng(ctx_.seed(), stream::kDropCloud), p_.drop_cloud_fraction};
  Drop drop_imu_{Rng(ctx_.seed(), stream::kDropImu), p_.drop_imu_fraction};
  Drop drop_rotor_speed_{Rng(ctx_.seed(), stream::kDropRotorSpeed), p_.drop_rotor_speed_fraction};
};

}  // namespace tabv::sim

TABV_REGISTER_COMPONENT(tabv::sim::SimComponent, "tabv::sim::SimComponent")
