// The planner component: plans with tabv::planner::Planner (search -> MINCO refinement -> verify)
// on the ESDF of the latest occupancy map, around start and goal, and publishes the trajectory the
// NMPC tracks. The decisions (when to replan, from which state) are tabv::planner::Replanner's; the
// field and the plan on the map (with the unseen-side margin, and its fallback) are map_planning.hpp's.
//
// Ports
// | port       | dir | IDL type                 | rate                              | QoS      |
// |------------|-----|--------------------------|-----------------------------------|----------|
// | odom       | in  | tabv::msgs::Odometry     | odometry rate (checks at check_rate_hz) | reliable |
// | goal       | in  | tabv::msgs::Goal         | per goal                          | latched  |
// | occupancy  | in  | tabv::msgs::OccupancyMap | mapping's publish rate            | latched  |
// | trajectory | out | tabv::msgs::Trajectory   | per plan                          | latched  |
// | planner_ack| out | tabv::msgs::Clock        | check_rate_hz (stamp checked)     | reliable |
// | ~/status   | out | tabv::msgs::Status       | per plan attempt and status_period_s | reliable |
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "tabv/baseline/previous_planner.hpp"
#include "tabv/mapping/esdf.hpp"
#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/model/msg_checks.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/braking.hpp"
#include "tabv/planner/esdf_field.hpp"
#include "tabv/planner/map_planning.hpp"
#include "tabv/planner/planner.hpp"
#include "tabv/planner/replanner.hpp"
#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"
#include "tabv/runtime/status.hpp"

namespace tabv::planner {

struct PlannerComponentParams {
  std::string vehicle_file;  ///< empty: model::VehicleParams{}, the paper's vehicle
  double check_rate_hz = 10.0;
  double status_period_s = 1.0;
  double esdf_max_distance_m = 2.0;
  bool unknown_is_occupied = false;
  /// Unknown voxels this close to an occupied one are obstacles (mapping::occupy_unknown_near_occupied):
  /// the unseen sides and back of a pillar whose front face the camera saw. 0: off.
  double unknown_near_occupied_m = 0.0;
  /// "proposed" (the paper's planner) or "previous" (the RA-L 2022-style baseline of
  /// components/baseline: no heading terms, a curvature limit), for the paper's Fig. 5 comparison.
  std::string planner = "proposed";
  /// An occupancy map message larger than this is rejected (a broken or hostile sender).
  double max_map_mb = 256.0;
  PlannerLimits limits;
  SearchParams search;
  RefinerOptions refiner;
  VerifyParams verify;
  RetryParams retry;
  ReplanParams replan;
  baseline::PreviousPlannerParams previous;
  template <class V>
  void visit(V& v) {
    v("vehicle_file", vehicle_file,
      {"", {}, {}, "vehicle params file (model library format); empty: the paper's vehicle"});
    v("check_rate_hz", check_rate_hz,
      {"Hz", 0.1, 1000.0,
       "replanning checks on odometry stamps that are multiples of 1 / rate (sim: planner_period_s)"});
    v("status_period_s", status_period_s, {"s", 0.01, 3600.0, "status period"});
    v("esdf_max_distance_m", esdf_max_distance_m, {"m", 0.2, 20.0, "ESDF truncation"});
    v("unknown_is_occupied", unknown_is_occupied, {"", {}, {}, "plan around unseen space (else through it)"});
    v("unknown_near_occupied_m", unknown_near_occupied_m,
      {"m", 0.0, 2.0, "unknown voxels this close to an occupied one are obstacles (0: off)"});
    v("planner", planner, {"", {}, {}, "proposed | previous (the RA-L 2022-style baseline)"});
    v("max_map_mb", max_map_mb, {"MB", 0.001, 4096.0, "occupancy maps larger than this are rejected"});
    v("limits", limits, {"", {}, {}, "motion limits and geometry (PlannerLimits)"});
    v("search", search, {"", {}, {}, "front end (SearchParams)"});
    v("refiner", refiner, {"", {}, {}, "MINCO back end (RefinerOptions)"});
    v("verify", verify, {"", {}, {}, "checks before publishing (VerifyParams)"});
    v("retry", retry, {"", {}, {}, "retries on failure (RetryParams)"});
    v("replan", replan, {"", {}, {}, "when and from where to replan (ReplanParams)"});
    v("previous", previous, {"", {}, {}, "the previous planner's back end (PreviousPlannerParams)"});
  }
};

// Only the odometry samples at checks (stamps multiple of *period_ns) reach the component: the
// others (the simulator's 200 Hz) would wake it for nothing.
SubscribeOptions check_samples_only(int64_t* period_ns) {
  SubscribeOptions o;
  o.filter = [](const void* sample, void* arg) {
    return static_cast<const tabv_msgs_Odometry*>(sample)->header.stamp_ns % *static_cast<const int64_t*>(arg) == 0;
  };
  o.filter_arg = period_ns;
  return o;
}

Planner make_planner(const PlannerComponentParams& p, const model::VehicleParams& vehicle) {
  if (p.planner == "proposed") return Planner(p.limits, p.search, p.refiner, p.verify, p.retry, vehicle);
  if (p.planner == "previous") {
    return baseline::make_previous_planner(p.limits, p.search, p.refiner, p.verify, p.retry, vehicle, p.previous);
  }
  throw Error("planner: param 'planner' = '" + p.planner + "': must be 'proposed' or 'previous'");
}

mapping::EsdfOptions esdf_options(const PlannerComponentParams& p) {
  mapping::EsdfOptions eo;
  eo.max_distance_m = p.esdf_max_distance_m;
  eo.unknown_policy = p.unknown_is_occupied ? mapping::UnknownPolicy::kOccupied : mapping::UnknownPolicy::kFree;
  return eo;
}

class PlannerComponent final : public Component {
 public:
  using Params = PlannerComponentParams;  // what `tabv params` lists

  explicit PlannerComponent(Context& ctx)
      : ctx_(ctx),
        p_(ctx.params().load<PlannerComponentParams>()),
        vehicle_(p_.vehicle_file.empty()
                     ? model::VehicleParams{}
                     : model::load_vehicle_params(ctx.resolve_path(p_.vehicle_file, "vehicle_file"))),
        planner_(make_planner(p_, vehicle_)),
        replanner_(p_.replan, p_.limits.vehicle_radius_m),
        fields_(p_.replan.esdf_resolution_m, p_.unknown_near_occupied_m, esdf_options(p_)),
        traj_pub_(ctx.advertise<tabv_msgs_Trajectory>("trajectory", QosProfile::latched())),
        status_(ctx) {
    set_string(traj_msg_->header.frame_id, "world");
    goal_sub_ =
        ctx.subscribe<tabv_msgs_Goal>("goal", QosProfile::latched(), [this](const tabv_msgs_Goal& m) { on_goal(m); });
    SubscribeOptions optional;
    optional.required = false;  // without a map the planner plans in free space (bounded by the window)
    map_sub_ = ctx.subscribe<tabv_msgs_OccupancyMap>(
        "occupancy", QosProfile::latched(), [this](const tabv_msgs_OccupancyMap& m) { on_map(m); }, optional);
    ack_pub_ = ctx.advertise<tabv_msgs_Clock>("planner_ack", QosProfile::reliable());
    check_period_ns_ = static_cast<int64_t>(std::llround(1e9 / p_.check_rate_hz));
    ctx.subscribe<tabv_msgs_Odometry>(
        "odom", QosProfile::reliable(), [this](const tabv_msgs_Odometry& m) { on_odometry(m); },
        check_samples_only(&check_period_ns_));
  }

 private:
  // A goal is applied at the first check after its stamp (the mission's check that sent it has
  // been acknowledged by then), so that a run does not depend on which component ran first.
  void on_goal(const tabv_msgs_Goal& m) {
    // Latched: a late start gets an old goal, so only a stamp from the future is wrong. A rejected
    // goal leaves the one in force (and its plan).
    model::InputError bad = model::check_goal(m, input_limits_);
    if (!bad) bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), input_limits_, false);
    if (bad) return reject("goal", &rejected_goal_, *bad);
    const Geofence& fence = p_.replan.geofence;
    if (!fence.contains(Eigen::Vector3d(m.p_W.x, m.p_W.y, m.p_W.z))) {
      char why[200];
      std::snprintf(why, sizeof why, "replan.geofence: p_W (%g, %g) is outside [%g, %g] x [%g, %g] m", m.p_W.x, m.p_W.y,
                    fence.min_xy_m->x(), fence.max_xy_m->x(), fence.min_xy_m->y(), fence.max_xy_m->y());
      return reject("goal", &rejected_goal_, why);
    }
    pending_goal_ = m;
    pending_goal_->header.frame_id = nullptr;  // the loaned string goes with the sample; not needed
  }

  void apply_goal(const tabv_msgs_Goal& m) {
    Goal g;
    g.p_W = Eigen::Vector3d(m.p_W.x, m.p_W.y, m.p_W.z);
    g.mode = m.allow_terrestrial && m.allow_aerial ? GoalMode::kAny
             : m.allow_aerial                      ? GoalMode::kAerial
                                                   : GoalMode::kTerrestrial;
    if (!m.allow_terrestrial && !m.allow_aerial) {
      status_.publish(StatusLevel::kError, "goal " + std::to_string(m.id) + " rejected: it allows no mode");
      return;
    }
    // A terrestrial arrival without a given heading keeps the heading of the approach; the planner
    // needs one, so it gets NaN only when the message's heading itself is not finite.
    g.heading_rad = m.has_heading ? m.yaw_rad : 0.0;
    if (!g.p_W.allFinite() || (m.has_heading && !std::isfinite(m.yaw_rad))) {
      status_.publish(StatusLevel::kError, "goal " + std::to_string(m.id) + " rejected: not finite");
      return;
    }
    goal_has_heading_ = m.has_heading;
    replanner_.set_goal(g, m.id);
    ctx_.log().info("goal %llu: (%.2f, %.2f, %.2f)", static_cast<unsigned long long>(m.id), g.p_W.x(), g.p_W.y(),
                    g.p_W.z());
  }

  // A rejected sample: one status naming the topic and the field, and the counters.
  void reject(const char* topic, model::InputRejections* counter, const std::string& why) {
    if (!counter->add()) return;
    ctx_.log().warn("%s rejected: %s", topic, why.c_str());
    status_.publish(StatusLevel::kWarn, std::string(topic) + " rejected: " + why,
                    {{"rejected_goal", rejected_goal_.count()},
                     {"rejected_occupancy", rejected_occupancy_.count()},
                     {"rejected_odom", rejected_odom_.count()}});
  }

  // What is wrong with a map message (the stream itself is checked as it is rasterised).
  model::InputError check_map(const tabv_msgs_OccupancyMap& m) const {
    if (!std::isfinite(m.resolution_m) || m.resolution_m < 1e-3 || m.resolution_m > 100.0) {
      return "resolution_m = " + std::to_string(m.resolution_m) + " m is not in [0.001, 100] m";
    }
    if (m.octomap_binary._length == 0 || m.octomap_binary._buffer == nullptr) {
      return std::string("octomap_binary is empty");
    }
    if (static_cast<double>(m.octomap_binary._length) > p_.max_map_mb * 1e6) {
      return "octomap_binary has " + std::to_string(m.octomap_binary._length) + " bytes, more than max_map_mb " +
             std::to_string(p_.max_map_mb) + " MB";
    }
    return model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), input_limits_, false);
  }

  void on_map(const tabv_msgs_OccupancyMap& m) {
    // A rejected map leaves the last good one in force.
    if (model::InputError bad = check_map(m)) return reject("occupancy", &rejected_occupancy_, *bad);
    try {
      mapping::OccupancyMapOptions o;
      o.resolution_m = m.resolution_m;
      // Rasterised from the stream itself: building the octree of every map cost about 9 ms.
      map_ = std::make_shared<mapping::PackedOccupancyMap>(m.octomap_binary._buffer, m.octomap_binary._length, o);
      map_changed_ = true;
      map_stamp_ns_ = m.header.stamp_ns;
      ++maps_;
    } catch (const std::exception& e) {
      reject("occupancy", &rejected_occupancy_, std::string("octomap_binary: ") + e.what());
    }
    // Now rather than at the next check: a map comes between checks, while the simulator steps
    // on (it waits for this component only at its checks), so the field is built beside the
    // physics instead of holding the check. It is the field the check would build: the same
    // window, the newest map, and nothing else changes field_ between checks.
    refresh_field();
  }

  // The collision check runs on the field of the last plan (its window, with or without the unseen
  // margin as it was planned), rebuilt from each new map.
  void refresh_field() {
    if (!map_changed_ || !field_) return;  // field_ is set only once there is a goal
    field_ = fields_.build(map_.get(), field_->bounds(), field_unseen_margin_);
    map_changed_ = false;
  }

  // Publishes a trajectory starting at start_time_s (clock time), planned at t_s; false (and an
  // error status) if the write fails.
  bool publish_trajectory(const model::Trajectory& trajectory, double start_time_s, double t_s) {
    model::trajectory_to_msg(trajectory.pieces(), trajectory.yaw_policy(), trajectory.yaw_rad(), &*traj_msg_);
    traj_msg_->header.stamp_ns = static_cast<int64_t>(t_s * 1e9);
    traj_msg_->id = ++trajectory_id_;
    traj_msg_->start_time_ns = static_cast<int64_t>(std::llround(start_time_s * 1e9));
    std::string error;
    if (!traj_pub_.publish(*traj_msg_, &error)) {
      publish_status(StatusLevel::kError, "cannot publish the trajectory: " + error, t_s);
      return false;
    }
    return true;
  }

  // Checks run on the odometry samples whose stamps are multiples of 1 / check_rate_hz (the ones
  // the simulator waits for with wait_planner), after the goal and map that came with them; the
  // ack follows the check, and the plan if there is one.
  void on_odometry(const tabv_msgs_Odometry& m) {
    if (m.header.stamp_ns % check_period_ns_ != 0) return;
    if (model::InputError bad = model::check_stamp(m.header.stamp_ns, ctx_.clock().now_ns(), input_limits_)) {
      return reject("odom", &rejected_odom_, *bad);  // a check at a time from another clock: none, no ack
    }
    goal_sub_.poll();
    map_sub_.poll();
    if (pending_goal_ && pending_goal_->header.stamp_ns < m.header.stamp_ns) {
      apply_goal(*pending_goal_);
      pending_goal_.reset();
    }
    // A bad state is no check (the plan in force stays); it is acknowledged all the same, so that
    // the simulator's lockstep goes on.
    if (model::InputError bad = model::check_odometry(m, input_limits_)) {
      reject("odom", &rejected_odom_, *bad);
    } else {
      check(m);
    }
    tabv_msgs_Clock ack{m.header.stamp_ns};
    ack_pub_.publish(ack);
  }

  void check(const tabv_msgs_Odometry& m) {
    const double t_s = static_cast<double>(m.header.stamp_ns) * 1e-9;
    const Eigen::Vector3d p(m.p_W.x, m.p_W.y, m.p_W.z);
    if (!p.allFinite()) return;
    refresh_field();  // done at the map's arrival unless it came with this check (poll above)
    if (waiting_for_map_source(t_s, p, model::yaw_rad_from_msg(m.q_WB), model::mode_from_msg(m.mode))) return;
    const ReplanReason reason = replanner_.should_replan(t_s, p, field_.get());
    if (reason == ReplanReason::kNone) {
      if (t_s >= next_status_s_) publish_status(StatusLevel::kInfo, "idle", t_s);
      return;
    }
    const double yaw = model::yaw_rad_from_msg(m.q_WB);
    plan(t_s, p, yaw, model::mode_from_msg(m.mode), reason);
  }

  void plan(double t_s, const Eigen::Vector3d& p, double yaw, model::Mode mode, ReplanReason reason) {
    double start_time_s = 0.0;
    const StartState start = replanner_.start_state(t_s, p, yaw, mode, &start_time_s);
    Goal goal = *replanner_.goal();
    if (!goal_has_heading_ && goal.mode != GoalMode::kAerial) {
      // No heading asked: arrive heading from the start towards the goal.
      const Eigen::Vector2d d = (goal.p_W - start.p_W).head<2>();
      goal.heading_rad = d.norm() > 1e-3 ? std::atan2(d.y(), d.x()) : start.heading_rad;
    }
    const Eigen::AlignedBox3d window =
        replanner_.window(start.p_W, goal.p_W, p_.limits.ground_height_m,
                          p_.limits.max_flight_height_m + p_.limits.vehicle_radius_m + p_.limits.safety_distance_m);
    MapPlanResult planned = plan_on_map(planner_, start, goal, map_.get(), window, &fields_);
    field_ = std::move(planned.field);
    field_unseen_margin_ = planned.unseen_margin;
    map_changed_ = false;
    PlanResult& r = planned.plan;
    if (planned.fell_back) {
      ++unseen_margin_fallbacks_;
      ctx_.log().info("no plan with unknown_near_occupied_m (%s): planned on the map as seen",
                      planned.margin_failure.c_str());
    }
    ++plans_;
    last_reason_ = ToString(reason);
    last_frontend_ms_ = 1e3 * r.frontend_s;
    last_backend_ms_ = 1e3 * r.backend_s;
    last_esdf_ms_ = planned.field_ms;
    if (!r.ok()) {
      ++failures_;
      replanner_.plan_failed(t_s);
      const std::string text =
          std::string("plan failed (") + last_reason_ + ", " + ToString(r.status) + "): " + r.message;
      if (failures_ <= 20 || failures_ % 100 == 0) ctx_.log().warn("%s", text.c_str());
      publish_status(StatusLevel::kWarn, text, t_s);
      // No new plan, and the one in force runs into what the map now shows: stop along the
      // reference (braking.hpp) rather than follow it on; the retries go on from there.
      // The stop starts at the next check, not lookahead_s ahead: planning time is not needed.
      // Still a failed plan (plan_failed above, same t_s): the retries go on from the stop.
      if (field_ && replanner_.collision_ahead(t_s, *field_))
        brake(t_s, p, yaw, mode, "the one in force runs into the map");
      return;
    }
    // Planning takes wall time while the simulator goes on: the start may have passed by now. From
    // rest, any later start is the same state, so the trajectory starts now; a replan from the
    // reference in force is continuous only at its start, so lateness is counted and reported.
    // On sim time the check's stamp is "now" (the simulator waits for the planner with
    // wait_planner; the clock a component reads lags /clock by a thread hop and would make runs
    // differ). On the wall clock it is the clock.
    const double now_s =
        ctx_.clock().type() == ClockType::kSim ? t_s : static_cast<double>(ctx_.clock().now_ns()) * 1e-9;
    const bool from_rest = replanner_.trajectory() == nullptr || start.v_W.norm() + std::abs(start.speed_mps) < 1e-6;
    last_late_s_ = 0.0;
    if (from_rest) {
      start_time_s = std::max(start_time_s, now_s + 1.0 / p_.check_rate_hz);
    } else if (now_s > start_time_s) {
      last_late_s_ = now_s - start_time_s;
      ++late_plans_;
    }
    if (!publish_trajectory(*r.trajectory, start_time_s, t_s)) return;
    replanner_.set_trajectory(r.trajectory, start_time_s, t_s);
    ctx_.log().info(
        "trajectory %llu (%s): %zu pieces, %.1f s; front end %.1f ms, back end %.1f ms; %zu occupied voxels (map of "
        "%.3f s)",
        static_cast<unsigned long long>(trajectory_id_), last_reason_.c_str(), r.trajectory->num_pieces(),
        r.trajectory->duration_s(), last_frontend_ms_, last_backend_ms_, fields_.last_occupied_voxels(),
        static_cast<double>(map_stamp_ns_) * 1e-9);
    if (last_late_s_ > 0.0) {
      publish_status(StatusLevel::kWarn,
                     "planned (" + last_reason_ + "), published " + std::to_string(last_late_s_) +
                         " s after its start: raise replan.lookahead_s",
                     t_s);
    } else {
      publish_status(StatusLevel::kInfo, std::string("planned (") + last_reason_ + ")", t_s);
    }
  }

  // Stops along the reference in force (braking.hpp), starting at the next check (planning time is
  // not needed), unless the reference is at rest already; the stop becomes the trajectory in force.
  void brake(double t_s, const Eigen::Vector3d& p, double yaw, model::Mode mode, const char* why) {
    if (replanner_.trajectory() == nullptr) return;
    double stop_time_s = 0.0;
    const StartState from = replanner_.start_state(t_s, p, yaw, mode, &stop_time_s, 1.0 / p_.check_rate_hz);
    if (from.v_W.norm() <= 0.05) return;
    const BrakingResult stop = braking_trajectory(from, p_.limits, p_.refiner.rest_accel_mps2, vehicle_);
    if (!stop.within_limits) {
      ctx_.log().warn("the stop from %.2f m/s (%s) is beyond a limit (%s): published all the same", from.v_W.norm(),
                      why, stop.verify.reason.c_str());
    }
    if (publish_trajectory(*stop.trajectory, stop_time_s, t_s)) {
      replanner_.set_trajectory(stop.trajectory, stop_time_s, t_s);
      ++brakes_;
      ctx_.log().warn("braking: trajectory %llu stops in %.1f s (%s)", static_cast<unsigned long long>(trajectory_id_),
                      stop.duration_s, why);
    }
  }

  // The map's publisher left (the mapping process ended): the map no longer grows, and what the
  // vehicle has not seen would stay free space to the plans. Stop (brake) and plan no more until a
  // map comes from a publisher that is back; true while waiting for it.
  bool waiting_for_map_source(double t_s, const Eigen::Vector3d& p, double yaw, model::Mode mode) {
    const bool here = map_sub_.matched() > 0;
    if (!map_source_lost_) {
      if (had_map_source_ && !here) {
        map_source_lost_ = true;
        maps_at_loss_ = maps_;
        ctx_.log().warn("the occupancy map's publisher left: stopping, no plans until a new map comes");
        brake(t_s, p, yaw, mode, "the map's publisher left");
        publish_status(StatusLevel::kWarn, "map publisher lost: stopped until a new map", t_s);
      }
      had_map_source_ = had_map_source_ || here;
      return map_source_lost_;
    }
    if (!here || maps_ == maps_at_loss_) {
      if (t_s >= next_status_s_) publish_status(StatusLevel::kWarn, "map publisher lost: stopped until a new map", t_s);
      return true;
    }
    map_source_lost_ = false;
    // The stop has ended by now (a replan at once) or the period replans it.
    ctx_.log().info("a new map from the occupancy map's publisher: planning again");
    return false;
  }

  void publish_status(StatusLevel level, const std::string& message, double t_s) {
    next_status_s_ = t_s + p_.status_period_s;
    status_.publish(level, message,
                    {{"plans", static_cast<double>(plans_)},
                     {"failures", static_cast<double>(failures_)},
                     {"brakes", static_cast<double>(brakes_)},
                     {"unseen_margin_fallbacks", static_cast<double>(unseen_margin_fallbacks_)},
                     {"trajectory_id", static_cast<double>(trajectory_id_)},
                     {"goal_id", static_cast<double>(replanner_.goal_id())},
                     {"frontend_ms", last_frontend_ms_},
                     {"backend_ms", last_backend_ms_},
                     {"esdf_ms", last_esdf_ms_},
                     {"occupied_voxels", static_cast<double>(fields_.last_occupied_voxels())},
                     {"late_plans", static_cast<double>(late_plans_)},
                     {"late_s", last_late_s_},
                     {"rejected_goal", rejected_goal_.count()},
                     {"rejected_occupancy", rejected_occupancy_.count()},
                     {"rejected_odom", rejected_odom_.count()}});
  }

  Context& ctx_;
  PlannerComponentParams p_;
  model::VehicleParams vehicle_;
  Planner planner_;
  Replanner replanner_;
  MapFields fields_;  ///< the planning window's ESDFs, from map_
  Publisher<tabv_msgs_Trajectory> traj_pub_;
  Publisher<tabv_msgs_Clock> ack_pub_;
  Subscription goal_sub_;
  std::optional<tabv_msgs_Goal> pending_goal_;  // numeric fields only
  Subscription map_sub_;
  int64_t check_period_ns_ = 100'000'000;
  Message<tabv_msgs_Trajectory> traj_msg_;
  StatusPublisher status_;
  std::shared_ptr<mapping::PackedOccupancyMap> map_;
  std::shared_ptr<EsdfField> field_;
  bool map_changed_ = false;
  bool goal_has_heading_ = false;
  double next_status_s_ = 0.0;
  std::uint64_t trajectory_id_ = 0;
  int plans_ = 0;
  int failures_ = 0;
  int brakes_ = 0;               ///< stopping trajectories published (after a failed plan, or the map's publisher lost)
  std::uint64_t maps_ = 0;       ///< maps taken
  bool had_map_source_ = false;  ///< a publisher of `occupancy` was matched once
  bool map_source_lost_ = false;    ///< it left, and no map has come from one that is back
  std::uint64_t maps_at_loss_ = 0;  ///< maps_ when it left
  /// Plans made on the map without unknown_near_occupied_m after the search failed with it.
  int unseen_margin_fallbacks_ = 0;
  bool field_unseen_margin_ = false;  ///< field_ has the unseen-side margin
  std::string last_reason_ = "none";
  double last_frontend_ms_ = 0.0;
  double last_backend_ms_ = 0.0;
  double last_esdf_ms_ = 0.0;
  int64_t map_stamp_ns_ = -1;
  int late_plans_ = 0;
  double last_late_s_ = 0.0;
  model::InputLimits input_limits_;
  model::InputRejections rejected_goal_;
  model::InputRejections rejected_occupancy_;
  model::InputRejections rejected_odom_;
};

}  // namespace tabv::planner

TABV_REGISTER_COMPONENT(tabv::planner::PlannerComponent, "tabv::planner::PlannerComponent")
