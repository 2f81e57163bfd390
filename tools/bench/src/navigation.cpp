#include "tabv/bench/navigation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include <Eigen/Geometry>

#include "tabv/mapping/occupancy_map.hpp"
#include "tabv/model/msg_conversions.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/msgs.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/sim/sim_params.hpp"
#include "tabv/sim/world_file.hpp"

#ifndef TABV_SOURCE_DIR
#define TABV_SOURCE_DIR "."
#endif
#ifndef TABV_COMPONENT_DIR
#define TABV_COMPONENT_DIR "."
#endif

namespace tabv::bench {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

constexpr double kAirDensity_kgpm3 = 1.225;
constexpr double kFigureOfMerit = 0.6;
constexpr double kModeDebounce_s = 0.1;

ComponentSpec* find_component(GraphSpec* spec, const std::string& library) {
  for (ComponentSpec& c : spec->components) {
    if (c.library == library) return &c;
  }
  return nullptr;
}

// A path as the components resolve it (Context::resolve_path): beside the graph file.
std::string resolve(const std::string& path, const std::string& graph_file) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::absolute(graph_file).parent_path() / p).lexically_normal().string();
}

std::string param_string(const ComponentSpec& c, const char* key, const std::string& fallback) {
  const YAML::Node n = config::detail::child(c.params, key);
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : fallback;
}

class Reader {
 public:
  Reader(dds_entity_t participant, const dds_topic_descriptor_t* desc, const std::string& topic, bool latched) {
    const dds_entity_t t = dds_create_topic(participant, desc, dds::to_dds_topic_name(topic).c_str(), nullptr, nullptr);
    if (t < 0) throw Error("navigation harness: cannot create topic " + topic + ": " + dds_strretcode(t));
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    if (latched) dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    reader_ = dds_create_reader(participant, t, q, nullptr);
    dds_delete_qos(q);
    if (reader_ < 0) throw Error("navigation harness: cannot read " + topic + ": " + dds_strretcode(reader_));
  }
  bool matched() const {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(reader_, &st);
    return st.current_count > 0;
  }
  template <class T, class F>
  int take(F&& f) {
    int total = 0;
    for (;;) {
      dds::LoanedSamples batch(reader_, 64);
      if (batch.size() == 0) return total;
      for (int i = 0; i < batch.size(); ++i) {
        if (!batch.info(i).valid_data) continue;
        f(*static_cast<const T*>(batch.sample(i)));
        ++total;
      }
    }
  }

 private:
  dds_entity_t reader_;
};

double value_of(const tabv_msgs_Status& m, const char* name, double fallback) {
  for (uint32_t i = 0; i < m.values._length; ++i) {
    if (m.values._buffer[i].name != nullptr && std::string(m.values._buffer[i].name) == name) {
      return m.values._buffer[i].value;
    }
  }
  return fallback;
}

struct ActiveTrajectory {
  std::shared_ptr<const model::Trajectory> trajectory;
  double start_time_s = 0.0;
};

}  // namespace

bool fence_planner_to_world(GraphSpec* spec, const Eigen::Vector2d& min_xy_m, const Eigen::Vector2d& max_xy_m) {
  ComponentSpec* planner_c = find_component(spec, "tabv_planner_component");
  if (planner_c == nullptr) return false;
  if (config::detail::child(config::detail::child(planner_c->params, "replan"), "geofence").IsDefined()) return false;
  planner_c->params["replan"]["geofence"]["min_xy_m"] = std::vector<double>{min_xy_m.x(), min_xy_m.y()};
  planner_c->params["replan"]["geofence"]["max_xy_m"] = std::vector<double>{max_xy_m.x(), max_xy_m.y()};
  return true;
}

bool fence_planner_to_world(GraphSpec* spec, const std::string& graph_file) {
  const ComponentSpec* sim_c = find_component(spec, "tabv_sim_component");
  if (sim_c == nullptr || param_string(*sim_c, "world_file", "").empty()) return false;
  // The file's bounds only: no forest generated.
  const sim::WorldInfo info = sim::parse_world_file(resolve(param_string(*sim_c, "world_file", ""), graph_file)).info;
  return fence_planner_to_world(spec, info.bounds.min_xy_m, info.bounds.max_xy_m);
}

NavigationResult run_navigation(const NavigationOptions& options) {
  const std::string graph_file =
      options.graph_file.empty() ? std::string(TABV_SOURCE_DIR) + "/config/navigation.yaml" : options.graph_file;
  GraphSpec spec = load_graph_file(graph_file);
  ComponentSpec* sim_c = find_component(&spec, "tabv_sim_component");
  ComponentSpec* mission_c = find_component(&spec, "tabv_mission_component");
  if (sim_c == nullptr || mission_c == nullptr) {
    throw Error(graph_file + ": a navigation graph needs tabv_sim_component and tabv_mission_component");
  }
  // The caller's files are relative to the working directory, not to the graph file.
  if (options.world_file) sim_c->params["world_file"] = fs::absolute(*options.world_file).string();
  if (options.goals_file) mission_c->params["goals_file"] = fs::absolute(*options.goals_file).string();
  if (options.planner) {
    ComponentSpec* planner_spec = find_component(&spec, "tabv_planner_component");
    if (planner_spec == nullptr) throw Error(graph_file + ": --planner needs a tabv_planner_component in the graph");
    planner_spec->params["planner"] = *options.planner;
  }

  // The plant: the sim file's profile, or --plant. INDI's lockstep answers the state the odometry
  // latency delivers, so its lockstep_odometry_latency_s must be the plant's (a mismatch makes the
  // run depend on thread timing, or wait for a command that cannot come yet).
  const std::string sim_file = param_string(*sim_c, "sim_file", "");
  sim::SimParams sim_params = sim_file.empty() ? sim::SimParams{} : sim::load_sim_params(resolve(sim_file, graph_file));
  const std::string plant = options.plant ? *options.plant : param_string(*sim_c, "plant", "");
  if (!plant.empty()) {
    const std::optional<sim::PlantProfile> profile = sim::plant_from_name(plant);
    if (!profile) {
      throw Error(graph_file + ": component '" + sim_c->name + "': plant '" + plant + "' is not ideal or realistic");
    }
    sim_params.plant = *profile;
  }
  if (options.plant) sim_c->params["plant"] = *options.plant;
  for (const auto& [key, value] : options.sim_params) sim_c->params[key] = value;
  if (ComponentSpec* indi_c = find_component(&spec, "tabv_indi_component")) {
    if (options.plant) indi_c->params["lockstep_odometry_latency_s"] = sim_params.odometry_latency_s();
    const std::string set = param_string(*indi_c, "lockstep_odometry_latency_s", "0");
    char* end = nullptr;
    const double set_s = std::strtod(set.c_str(), &end);  // not a number: the component's loader says so
    // Used only in INDI's lockstep (lockstep_control_period_s > 0).
    const bool lockstep = std::strtod(param_string(*indi_c, "lockstep_control_period_s", "0").c_str(), nullptr) > 0.0;
    if (lockstep && end != set.c_str() && *end == '\0' && std::abs(set_s - sim_params.odometry_latency_s()) > 1e-9) {
      throw Error(graph_file + ": component '" + indi_c->name + "': lockstep_odometry_latency_s is " + set +
                  " s but the simulator's " + sim::to_string(sim_params.plant) + " plant delivers odometry " +
                  config::detail::number_text(sim_params.odometry_latency_s()) + " s late");
    }
  }

  NavigationResult result;
  result.plant = sim::to_string(sim_params.plant);
  result.seed = options.seed;
  result.world_file = resolve(param_string(*sim_c, "world_file", ""), graph_file);
  // The world as the simulator builds it: its file with the sim component's seed.
  std::optional<sim::World> world;
  if (!param_string(*sim_c, "world_file", "").empty()) {
    world = sim::load_world(result.world_file, component_seed(options.seed, sim_c->full_name()));
    result.obstacles = world->obstacles();
    result.bounds_min_xy_m = world->info().bounds.min_xy_m;
    result.bounds_max_xy_m = world->info().bounds.max_xy_m;
    fence_planner_to_world(&spec, world->info().bounds.min_xy_m, world->info().bounds.max_xy_m);
  }
  const ComponentSpec* nmpc_c = find_component(&spec, "tabv_nmpc_component");
  const std::string vehicle_file = nmpc_c ? param_string(*nmpc_c, "vehicle_file", "") : "";
  const model::VehicleParams vehicle =
      vehicle_file.empty() ? model::VehicleParams{} : model::load_vehicle_params(resolve(vehicle_file, graph_file));
  const double rotor_area_m2 = M_PI * std::pow(sim::SimParams{}.rotor_radius_m, 2);

  RunOptions run;
  run.seed = options.seed;
  run.realtime = options.realtime;
  run.allow_library_paths = options.allow_library_paths;
  run.library_dirs = {TABV_COMPONENT_DIR};
  const dds_domainid_t domain = dds::resolve_domain_id(std::nullopt, spec.domain_id);
  dds::ensure_domain(domain, spec.dds_config);
  const dds_entity_t pp = dds::create_participant(domain, "/navigation_harness", dds::kUserDataTool);
  if (pp < 0) throw Error(std::string("navigation harness: no DDS participant: ") + dds_strretcode(pp));
  struct Participant {
    dds_entity_t pp;
    ~Participant() { dds_delete(pp); }
  } participant{pp};
  Reader truth(pp, &tabv_msgs_Odometry_desc, sim_c->full_name() + "/ground_truth", false);
  Reader sim_status(pp, &tabv_msgs_Status_desc, sim_c->full_name() + "/status", false);
  Reader mission_status(pp, &tabv_msgs_Status_desc, mission_c->full_name() + "/status", false);
  const ComponentSpec* planner_c = find_component(&spec, "tabv_planner_component");
  std::unique_ptr<Reader> planner_status;
  if (planner_c != nullptr) {
    planner_status = std::make_unique<Reader>(pp, &tabv_msgs_Status_desc, planner_c->full_name() + "/status", false);
  }
  Reader trajectory(pp, &tabv_msgs_Trajectory_desc, "/trajectory", true);
  Reader thrust(pp, &tabv_msgs_RotorThrustCommand_desc, "/rotor_thrust_cmd", false);
  Reader occupancy(pp, &tabv_msgs_OccupancyMap_desc, "/occupancy", true);

  std::vector<uint8_t> last_map;
  double last_map_resolution = 0.1;
  ActiveTrajectory active, pending;
  double sq_error_sum = 0.0;
  int error_count = 0;
  double last_path_t = -1.0;
  bool have_prev = false;
  Eigen::Vector3d prev_p = Eigen::Vector3d::Zero();
  bool prev_aerial = false;
  bool stable_aerial = false;
  double candidate_since_s = std::numeric_limits<double>::quiet_NaN();
  double last_thrust_t = std::numeric_limits<double>::quiet_NaN();
  double last_power_W = 0.0;
  bool mission_ended = false;
  bool mission_stopped = false;
  double sim_t = 0.0;

  {
    Graph graph(std::move(spec), run);
    // The recorder must match before the simulator starts stepping.
    const auto match_deadline = SteadyClock::now() + std::chrono::seconds(10);
    while (!truth.matched() && SteadyClock::now() < match_deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    graph.start();
    const auto wall_start = SteadyClock::now();
    auto next_progress = wall_start;
    const auto on_truth = [&](const tabv_msgs_Odometry& m) {
      const double t = static_cast<double>(m.header.stamp_ns) * 1e-9;
      sim_t = std::max(sim_t, t);
      const Eigen::Vector3d p(m.p_W.x, m.p_W.y, m.p_W.z);
      const bool aerial = m.mode == tabv_msgs_MODE_AERIAL;
      if (pending.trajectory && t >= pending.start_time_s) {
        active = pending;
        pending = {};
      }
      double err = std::numeric_limits<double>::quiet_NaN();
      if (active.trajectory) {
        Eigen::Vector3d d[5];
        active.trajectory->flat_derivatives(std::clamp(t - active.start_time_s, 0.0, active.trajectory->duration_s()),
                                            d);
        // On the ground the reference height is the contact height (the polynomial's z is not used).
        Eigen::Vector3d ref = d[0];
        if (active.trajectory->mode_at(t - active.start_time_s) == model::Mode::kTerrestrial) {
          ref.z() = vehicle.contact_height_m();
        }
        err = (ref - p).norm();
        sq_error_sum += err * err;
        ++error_count;
        if (world) {
          const double c = world->signed_distance(ref, nullptr);
          if (c < result.min_reference_clearance_m) {
            result.min_reference_clearance_m = c;
            result.min_reference_clearance_time_s = t;
          }
        }
      }
      if (world) {
        const Eigen::Vector2d out = (p.head<2>() - result.bounds_max_xy_m)
                                        .cwiseMax(result.bounds_min_xy_m - p.head<2>())
                                        .cwiseMax(Eigen::Vector2d::Zero());
        result.max_outside_bounds_m = std::max(result.max_outside_bounds_m, out.norm());
        const double c = world->signed_distance(p, nullptr);
        if (c < result.min_clearance_m) {
          result.min_clearance_m = c;
          result.min_clearance_time_s = t;
        }
      }
      if (have_prev) {
        const double step = (p - prev_p).norm();
        result.distance_m += step;
        if (aerial || prev_aerial) result.flight_distance_m += step;
      }
      // A mode switch counts when the new contact state has lasted kModeDebounce_s (a wheel
      // bouncing off the ground for a few milliseconds is not a takeoff).
      if (!have_prev) {
        stable_aerial = aerial;
      } else if (aerial != stable_aerial) {
        if (!std::isfinite(candidate_since_s)) candidate_since_s = t;
        if (t - candidate_since_s >= kModeDebounce_s) {
          stable_aerial = aerial;
          ++result.mode_switches;
          candidate_since_s = std::numeric_limits<double>::quiet_NaN();
        }
      } else {
        candidate_since_s = std::numeric_limits<double>::quiet_NaN();
      }
      have_prev = true;
      prev_p = p;
      prev_aerial = aerial;
      if (options.keep_path && t - last_path_t >= 0.05 - 1e-9) {
        last_path_t = t;
        const Eigen::Vector3d v_W(m.v_W.x, m.v_W.y, m.v_W.z);
        const Eigen::Matrix3d R_WB = Eigen::Quaterniond(m.q_WB.w, m.q_WB.x, m.q_WB.y, m.q_WB.z).toRotationMatrix();
        const Eigen::Vector3d x_B = R_WB.col(0);
        const double yaw = std::atan2(x_B.y(), x_B.x());
        const Eigen::Vector2d side(-std::sin(yaw), std::cos(yaw));  // horizontal y_B
        const double slip = side.dot(v_W.head<2>());
        const double yaw_rate = (R_WB * Eigen::Vector3d(m.w_B.x, m.w_B.y, m.w_B.z)).z();
        const double tilt = std::acos(std::clamp(R_WB(2, 2), -1.0, 1.0));
        result.path.push_back({t, p, v_W.norm(), aerial, err, yaw, slip, yaw_rate, tilt});
      }
    };
    const auto on_thrust = [&](const tabv_msgs_RotorThrustCommand& m) {
      const double t = static_cast<double>(m.header.stamp_ns) * 1e-9;
      double power = 0.0;
      for (double f : m.thrust_N)
        power += std::pow(std::max(0.0, f), 1.5) / std::sqrt(2.0 * kAirDensity_kgpm3 * rotor_area_m2);
      power /= kFigureOfMerit;
      if (std::isfinite(last_thrust_t) && t > last_thrust_t) result.energy_J += last_power_W * (t - last_thrust_t);
      last_thrust_t = t;
      last_power_W = power;
    };
    // The run ends at the mission's check that ended it (end_ns): what the components wrote after
    // it is not counted, so that the figures do not depend on how soon this loop sees the status
    // (the simulator steps on meanwhile). The truth and thrust samples are used one round after
    // they were taken: one stamped after end_ns was written after the mission's status, so that
    // status has been taken by then. In lockstep every output up to end_ns has been written once the
    // simulator has stepped past it, that is once a truth sample after end_ns has come.
    std::vector<tabv_msgs_Odometry> truth_in;
    std::vector<tabv_msgs_RotorThrustCommand> thrust_in;
    int64_t end_ns = -1;
    int64_t newest_truth_ns = -1;
    SteadyClock::time_point ended_at;
    const auto counts = [&](int64_t stamp_ns) { return end_ns < 0 || stamp_ns <= end_ns; };
    for (;;) {
      int n = 0;
      n += mission_status.take<tabv_msgs_Status>([&](const tabv_msgs_Status& m) {
        if (mission_ended) return;
        result.goals_total = static_cast<int>(value_of(m, "goals_total", result.goals_total));
        result.goals_reached = static_cast<int>(value_of(m, "goals_reached", result.goals_reached));
        result.goals_unreachable = static_cast<int>(value_of(m, "goals_unreachable", result.goals_unreachable));
        const std::string text = m.message != nullptr ? m.message : "";
        if (value_of(m, "done", 0.0) > 0.5) mission_ended = true;
        if (text.rfind("mission stopped", 0) == 0) {
          mission_ended = true;
          mission_stopped = true;
        }
        if (mission_ended) {
          const double time_s = value_of(m, "time_s", std::numeric_limits<double>::quiet_NaN());
          end_ns = std::isfinite(time_s) ? std::llround(time_s * 1e9) : m.header.stamp_ns;
          ended_at = SteadyClock::now();
        }
      });
      for (const tabv_msgs_Odometry& m : truth_in) {
        if (counts(m.header.stamp_ns)) on_truth(m);
      }
      for (const tabv_msgs_RotorThrustCommand& m : thrust_in) {
        if (counts(m.header.stamp_ns)) on_thrust(m);
      }
      truth_in.clear();
      thrust_in.clear();
      if (mission_ended && (newest_truth_ns > end_ns || SteadyClock::now() - ended_at > std::chrono::seconds(2))) {
        break;
      }
      n += trajectory.take<tabv_msgs_Trajectory>([&](const tabv_msgs_Trajectory& m) {
        if (!counts(m.header.stamp_ns)) return;
        ActiveTrajectory a;
        try {
          a.trajectory = std::make_shared<const model::Trajectory>(model::trajectory_from_msg(m, vehicle));
        } catch (const std::exception&) {
          return;  // the NMPC rejects it too (its status says so)
        }
        a.start_time_s = static_cast<double>(m.start_time_ns) * 1e-9;
        PlannedTrajectory planned;
        planned.id = m.id;
        planned.start_time_s = a.start_time_s;
        Eigen::Vector3d d[5];
        for (double t = 0.0; options.keep_path && t <= a.trajectory->duration_s(); t += 0.1) {
          a.trajectory->flat_derivatives(t, d);
          planned.points.push_back(d[0]);
          planned.aerial.push_back(a.trajectory->mode_at(t) == model::Mode::kAerial);
        }
        if (world) {
          // On the true world, terrestrial pieces at the contact height (as the tracking error).
          for (double t = 0.0; t <= a.trajectory->duration_s(); t += 0.02) {
            a.trajectory->flat_derivatives(t, d);
            if (a.trajectory->mode_at(t) == model::Mode::kTerrestrial) d[0].z() = vehicle.contact_height_m();
            const double c = world->signed_distance(d[0], nullptr);
            if (c < planned.true_min_clearance_m) {
              planned.true_min_clearance_m = c;
              planned.true_min_clearance_time_s = a.start_time_s + t;
            }
          }
        }
        result.trajectories.push_back(std::move(planned));
        pending = a;  // in force from its start time on
      });
      n += truth.take<tabv_msgs_Odometry>([&](const tabv_msgs_Odometry& m) {
        newest_truth_ns = std::max(newest_truth_ns, m.header.stamp_ns);
        truth_in.push_back(m);
        truth_in.back().header.frame_id = nullptr;  // the loaned string goes back with the sample
      });
      n += thrust.take<tabv_msgs_RotorThrustCommand>([&](const tabv_msgs_RotorThrustCommand& m) {
        thrust_in.push_back(m);
        thrust_in.back().header.frame_id = nullptr;
      });
      n += sim_status.take<tabv_msgs_Status>([&](const tabv_msgs_Status& m) {
        if (!counts(m.header.stamp_ns)) return;
        result.collisions = std::max(result.collisions, static_cast<int>(value_of(m, "collisions", 0.0)));
        result.lockstep_timeouts =
            std::max(result.lockstep_timeouts, static_cast<int>(value_of(m, "lockstep_timeouts", 0.0)));
        result.dropped_clouds = std::max(result.dropped_clouds, static_cast<int>(value_of(m, "dropped_clouds", 0.0)));
        result.dropped_sensor_samples =
            std::max(result.dropped_sensor_samples,
                     static_cast<int>(value_of(m, "dropped_clouds", 0.0) + value_of(m, "dropped_imu", 0.0) +
                                      value_of(m, "dropped_rotor_speeds", 0.0)));
      });
      if (planner_status) {
        n += planner_status->take<tabv_msgs_Status>([&](const tabv_msgs_Status& m) {
          if (!counts(m.header.stamp_ns)) return;
          result.replans = std::max(result.replans, static_cast<int>(value_of(m, "plans", 0.0)));
          result.plan_failures = std::max(result.plan_failures, static_cast<int>(value_of(m, "failures", 0.0)));
          result.late_plans = std::max(result.late_plans, static_cast<int>(value_of(m, "late_plans", 0.0)));
        });
      }
      occupancy.take<tabv_msgs_OccupancyMap>([&](const tabv_msgs_OccupancyMap& m) {
        if (!counts(m.header.stamp_ns)) return;
        last_map.assign(m.octomap_binary._buffer, m.octomap_binary._buffer + m.octomap_binary._length);
        last_map_resolution = m.resolution_m;
      });
      const auto now = SteadyClock::now();
      result.wall_time_s = std::chrono::duration<double>(now - wall_start).count();
      if (options.progress && now >= next_progress) {
        next_progress = now + std::chrono::milliseconds(500);
        options.progress({sim_t, result.wall_time_s, result.distance_m, result.goals_reached, result.goals_total,
                          prev_aerial, result.replans, result.collisions});
      }
      if (options.should_stop && options.should_stop()) {
        result.failure = "stopped before the mission ended";
        break;
      }
      // A component's Context::fail_run (a lockstep timeout of the simulator or of INDI): not a valid run.
      if (const std::vector<std::string> failed = graph.run_failures(); !failed.empty()) {
        result.failure = "the run failed: " + failed.front();
        break;
      }
      if (sim_t > options.max_sim_time_s) {
        result.failure =
            "mission not over after " + config::detail::number_text(options.max_sim_time_s) + " s of sim time";
        break;
      }
      if (result.wall_time_s > options.max_wall_time_s) {
        result.failure =
            "mission not over after " + config::detail::number_text(options.max_wall_time_s) + " s of wall time";
        break;
      }
      if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    graph.stop();
    result.realtime = graph.realtime_report();
  }
  result.sim_time_s = sim_t;
  result.real_time_factor = result.wall_time_s > 0.0 ? sim_t / result.wall_time_s : 0.0;
  result.tracking_rmse_m = error_count > 0 ? std::sqrt(sq_error_sum / error_count) : 0.0;
  result.map_resolution_m = last_map_resolution;
  if (!last_map.empty()) {
    try {
      mapping::OccupancyMapOptions o;
      o.resolution_m = last_map_resolution;
      result.mapped_voxels = mapping::OccupancyMap::from_binary(last_map.data(), last_map.size(), o).occupied_voxels();
    } catch (const std::exception&) {
      // the report then shows no map; the mapping component's status tells why
    }
  }
  if (result.failure.empty()) {
    if (mission_stopped) {
      result.failure = "mission stopped: a goal was unreachable";
    } else if (result.goals_reached < result.goals_total) {
      result.failure = std::to_string(result.goals_total - result.goals_reached) + " goal(s) not reached";
    } else if (result.collisions > 0) {
      result.failure = std::to_string(result.collisions) + " collision(s)";
    } else if (result.max_outside_bounds_m > kMaxOutsideBounds_m) {
      result.failure = "left the world's bounds by " + config::detail::number_text(result.max_outside_bounds_m) + " m";
    }
  }
  result.success = result.failure.empty() && result.goals_total > 0;
  if (!result.success && result.failure.empty()) result.failure = "no goal";
  return result;
}

nlohmann::json to_json(const NavigationResult& r) {
  nlohmann::json j;
  j["goals_reached"] = r.goals_reached;
  j["goals_total"] = r.goals_total;
  j["goals_unreachable"] = r.goals_unreachable;
  j["success"] = r.success;
  j["failure"] = r.failure;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = r.min_clearance_m;
  j["min_clearance_time_s"] = r.min_clearance_time_s;
  j["min_reference_clearance_m"] = r.min_reference_clearance_m;
  j["min_reference_clearance_time_s"] = r.min_reference_clearance_time_s;
  j["max_outside_bounds_m"] = r.max_outside_bounds_m;
  j["lockstep_timeouts"] = r.lockstep_timeouts;
  j["dropped_sensor_samples"] = r.dropped_sensor_samples;
  j["dropped_clouds"] = r.dropped_clouds;
  j["distance_m"] = r.distance_m;
  j["flight_distance_m"] = r.flight_distance_m;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.real_time_factor;
  j["replans"] = r.replans;
  // Per plan: its least true clearance over its whole duration and when (diagnostic: a plan through
  // an unseen obstacle shows as < 0 here even if a later plan replaced it in time).
  nlohmann::json plans = nlohmann::json::array();
  for (const PlannedTrajectory& p : r.trajectories) {
    plans.push_back({{"id", p.id},
                     {"start_time_s", p.start_time_s},
                     {"true_min_clearance_m", p.true_min_clearance_m},
                     {"true_min_clearance_time_s", p.true_min_clearance_time_s}});
  }
  j["plans"] = plans;
  j["plan_failures"] = r.plan_failures;
  j["late_plans"] = r.late_plans;
  j["tracking_rmse_m"] = r.tracking_rmse_m;
  j["energy_J"] = r.energy_J;
  j["energy_model"] = "ideal momentum theory per rotor, rho 1.225 kg/m^3, figure of merit 0.6";
  j["mode_switches"] = r.mode_switches;
  j["world_file"] = r.world_file;
  j["plant"] = r.plant;
  j["seed"] = r.seed;
  return j;
}

}  // namespace tabv::bench
