// The planning benchmark harness (see tabv/bench/planning.hpp).
#include "tabv/bench/planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "tabv/baseline/previous_planner.hpp"
#include "tabv/config/error.hpp"
#include "tabv/mapping/esdf.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/planner/esdf_field.hpp"
#include "tabv/planner/planner.hpp"

namespace tabv::bench {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string fmt(const char* f, double a, double b, double c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

std::string default_world_file() { return std::string(TABV_SOURCE_DIR) + "/config/worlds/forest50.yaml"; }

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

nlohmann::json stats_json(const Stats& s) { return {{"mean", s.mean}, {"median", s.median}, {"p95", s.p95}}; }

// The planner's failure kind.
std::string planner_failure(const planner::PlanResult& r) {
  using planner::PlanStatus;
  using planner::SearchStatus;
  switch (r.status) {
    case PlanStatus::kSuccess:
      return "";
    case PlanStatus::kAtGoal:
      return "at_goal";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kNoPath:
      if (r.search.status == SearchStatus::kTimeLimit) return "search_time_limit";
      if (r.search.status == SearchStatus::kExpansionLimit) return "search_expansion_limit";
      return "no_path";
    case PlanStatus::kRefineFailed:
      return "refine_failed";
    case PlanStatus::kInfeasible:
      return "planner_infeasible";
  }
  return "unknown";
}

}  // namespace

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  // Nearest-rank 95th percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95 = v[std::clamp<std::size_t>(rank, 1, n) - 1];
  return s;
}

TrajectoryCheck check_trajectory(const model::Trajectory& trajectory, const sim::World& world, const CheckParams& p) {
  TrajectoryCheck c;
  c.min_clearance_m = std::numeric_limits<double>::infinity();
  c.duration_s = trajectory.duration_s();
  const double tol = p.limit_tolerance;
  const sim::WorldInfo& info = world.info();
  std::string first_kind;
  std::ostringstream first;
  auto violate = [&](const char* kind, double t, double value, double bound, bool collision) {
    if (collision)
      c.collision = true;
    else
      c.infeasible = true;
    if (!first_kind.empty()) return;
    first_kind = kind;
    first << kind << ": " << value << " beyond " << bound << " at t = " << t << " s";
  };
  const int n = std::max(2, static_cast<int>(std::ceil(c.duration_s / p.check_period_s)) + 1);
  const double dt = c.duration_s / (n - 1);
  Eigen::Vector3d d[5];
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const double t = k == n - 1 ? c.duration_s : k * dt;
    trajectory.flat_derivatives(t, d);
    const bool ground = trajectory.mode_at(t) == model::Mode::kTerrestrial;
    const Eigen::Vector3d& pos = d[0];
    if (k > 0) {
      const double step = (pos - previous).norm();
      c.length_m += step;
      if (!ground) {
        c.flight_length_m += step;
        c.flight_time_s += dt;
      }
    }
    previous = pos;
    ++c.samples;

    // Collision on the true world (ground excluded) with the vehicle radius.
    const double clearance = world.signed_distance(pos);
    c.min_clearance_m = std::min(c.min_clearance_m, clearance);
    if (clearance < p.vehicle_radius_m) violate("collision", t, clearance, p.vehicle_radius_m, true);
    if (!ground && pos.z() < p.ground_body_height_m - p.ground_height_tolerance_m) {
      violate("below_ground", t, pos.z(), p.ground_body_height_m - p.ground_height_tolerance_m, true);
    }
    // Map: xy bounds and the flight ceiling (a flag; a failure only with strict_map).
    const Eigen::Vector2d below = info.bounds.min_xy_m - pos.head<2>();
    const Eigen::Vector2d above = pos.head<2>() - info.bounds.max_xy_m;
    const double excursion = std::max({below.maxCoeff(), above.maxCoeff(), pos.z() - info.ceiling_m, 0.0});
    if (excursion > 0.0) {
      if (!c.left_map)
        c.left_map_detail = "at t = " + std::to_string(t) + " s, p = (" + std::to_string(pos.x()) + ", " +
                            std::to_string(pos.y()) + ", " + std::to_string(pos.z()) + ")";
      c.left_map = true;
      c.max_map_excursion_m = std::max(c.max_map_excursion_m, excursion);
      if (p.strict_map) violate("out_of_map", t, excursion, 0.0, false);
    }

    Eigen::Vector3d v = d[1], a = d[2];
    if (ground) {  // the reference holds the contact height: the motion is horizontal
      v.z() = 0.0;
      a.z() = 0.0;
    }
    c.max_speed_mps = std::max(c.max_speed_mps, v.norm());
    if (v.norm() > tol * p.max_speed_mps) violate("speed", t, v.norm(), tol * p.max_speed_mps, false);
    c.max_accel_mps2 = std::max(c.max_accel_mps2, a.norm());
    if (a.norm() > tol * p.max_accel_mps2) violate("acceleration", t, a.norm(), tol * p.max_accel_mps2, false);

    if (ground) {
      const double dev = std::abs(pos.z() - p.ground_body_height_m);
      c.max_ground_deviation_m = std::max(c.max_ground_deviation_m, dev);
      if (dev > p.ground_height_tolerance_m) violate("ground_height", t, dev, p.ground_height_tolerance_m, false);
      // Heading of eq. 8, phi = atan2(v_y, v_x) (the same for eta = -1): its rate is
      // (v_x a_y - v_y a_x) / |v|^2 and its acceleration the derivative of that.
      const double s = d[1].x() * d[1].x() + d[1].y() * d[1].y();
      if (std::sqrt(s) >= p.min_heading_speed_mps) {
        const double num = d[1].x() * d[2].y() - d[1].y() * d[2].x();
        const double num_dot = d[1].x() * d[3].y() - d[1].y() * d[3].x();
        const double s_dot = 2.0 * (d[1].x() * d[2].x() + d[1].y() * d[2].y());
        const double w = num / s;
        const double w_dot = (num_dot * s - num * s_dot) / (s * s);
        c.max_heading_rate_radps = std::max(c.max_heading_rate_radps, std::abs(w));
        c.max_heading_accel_radps2 = std::max(c.max_heading_accel_radps2, std::abs(w_dot));
        if (std::abs(w) > tol * p.max_heading_rate_radps) {
          violate("heading_rate", t, std::abs(w), tol * p.max_heading_rate_radps, false);
        }
        if (std::abs(w_dot) > tol * p.max_heading_accel_radps2) {
          violate("heading_acceleration", t, std::abs(w_dot), tol * p.max_heading_accel_radps2, false);
        }
      }
    }
  }
  c.reason = first_kind;
  c.detail = first.str();
  c.ok = first_kind.empty();
  return c;
}

nlohmann::json world_to_json(const sim::World& world, std::uint64_t seed) {
  nlohmann::json obstacles = nlohmann::json::array();
  for (const sim::Obstacle& o : world.obstacles()) {
    nlohmann::json j;
    j["shape"] = sim::to_string(o.shape);
    j["kind"] = sim::to_string(o.kind);
    j["center_xy_m"] = vec(o.center_xy_m);
    if (o.shape == sim::Obstacle::Shape::kBox) {
      j["size_xy_m"] = vec(Eigen::Vector2d(2.0 * o.half_size_xy_m));
      j["yaw_rad"] = o.yaw_rad;
    } else {
      j["radius_m"] = o.radius_m;
    }
    j["base_z_m"] = o.base_z_m;
    j["height_m"] = o.height_m;
    obstacles.push_back(j);
  }
  const sim::WorldInfo& info = world.info();
  nlohmann::json w;
  w["name"] = info.name;
  w["seed"] = seed;
  w["bounds_m"] = {{"min_xy", vec(info.bounds.min_xy_m)}, {"max_xy", vec(info.bounds.max_xy_m)}};
  w["ceiling_m"] = info.ceiling_m;
  if (info.start_xy_m) w["start_xy_m"] = vec(*info.start_xy_m);
  if (info.goal_xy_m) w["goal_xy_m"] = vec(*info.goal_xy_m);
  w["obstacles"] = obstacles;
  return w;
}

nlohmann::json trajectory_to_json(const model::Trajectory& trajectory) {
  nlohmann::json pieces = nlohmann::json::array();
  for (const model::TrajectoryPiece& piece : trajectory.pieces()) {
    nlohmann::json coeffs = nlohmann::json::array();
    for (const Eigen::Vector3d& c : piece.coeffs) coeffs.push_back(vec(c));
    pieces.push_back({{"duration_s", piece.duration_s},
                      {"mode", model::ToString(piece.mode)},
                      {"direction", piece.direction},
                      {"coeffs", coeffs}});
  }
  return {{"yaw_policy", trajectory.yaw_policy() == model::YawPolicy::kAlongVelocity ? "along_velocity" : "constant"},
          {"yaw_rad", trajectory.yaw_rad()},
          {"duration_s", trajectory.duration_s()},
          {"pieces", pieces}};
}

namespace {

nlohmann::json trial_json(const PlanningTrial& t) {
  nlohmann::json j;
  j["trial"] = t.index;
  j["seed"] = t.seed;
  j["success"] = t.success;
  j["failure"] = t.failure;
  j["detail"] = t.detail;
  j["planner_status"] = t.planner_status;
  j["planner_message"] = t.planner_message;
  j["planner_verify_ok"] = t.planner_verify_ok;
  j["attempts"] = t.attempts;
  j["frontend_ms"] = t.frontend_ms;
  j["backend_ms"] = t.backend_ms;
  j["total_ms"] = t.total_ms;
  j["esdf_ms"] = t.esdf_ms;
  j["search_expansions"] = t.search_expansions;
  j["heuristic_ms"] = t.heuristic_ms;
  if (t.trajectory) {
    const TrajectoryCheck& c = t.check;
    j["length_m"] = c.length_m;
    j["flight_fraction"] = c.length_m > 0 ? c.flight_length_m / c.length_m : 0.0;
    j["duration_s"] = c.duration_s;
    j["check"] = {{"ok", c.ok},
                  {"reason", c.reason},
                  {"detail", c.detail},
                  {"min_clearance_m", c.min_clearance_m},
                  {"max_speed_mps", c.max_speed_mps},
                  {"max_accel_mps2", c.max_accel_mps2},
                  {"max_heading_rate_radps", c.max_heading_rate_radps},
                  {"max_heading_accel_radps2", c.max_heading_accel_radps2},
                  {"max_ground_deviation_m", c.max_ground_deviation_m},
                  {"left_map", c.left_map},
                  {"max_map_excursion_m", c.max_map_excursion_m},
                  {"left_map_detail", c.left_map_detail},
                  {"samples", c.samples}};
  }
  return j;
}

// One plan of a trial and the independent check of its trajectory; fills the planner's fields of *t.
void plan_trial(const planner::Planner& planner, const planner::StartState& start, const planner::Goal& goal,
                const planner::DistanceField& field, const sim::World& world, const CheckParams& check,
                PlanningTrial* t) {
  try {
    const auto t1 = Clock::now();
    const planner::PlanResult r = planner.Plan(start, goal, &field);
    t->total_ms = ms_since(t1);
    t->frontend_ms = 1e3 * r.frontend_s;
    t->backend_ms = 1e3 * r.backend_s;
    t->planner_status = planner::ToString(r.status);
    t->planner_message = r.message;
    t->planner_verify_ok = r.verify.ok;
    t->attempts = r.attempts;
    t->search_expansions = r.search.expanded_nodes;
    t->heuristic_ms = 1e3 * r.search.heuristic_time_s;
    t->path = r.search.path;
    t->trajectory = r.trajectory;
    if (r.trajectory) {
      t->check = check_trajectory(*r.trajectory, world, check);
      t->success = t->check.ok;
      t->failure = t->check.reason;
      t->detail = t->check.detail;
    } else {
      t->failure = planner_failure(r);
      t->detail = r.message;
      if (t->failure.empty()) t->failure = "no_trajectory";
    }
  } catch (const std::exception& e) {
    t->success = false;
    t->failure = "exception";
    t->detail = e.what();
  }
}

void count_trial(const PlanningTrial& t, PlanningResult* result) {
  if (t.trajectory) {
    if (t.check.collision) ++result->collisions;
    if (t.check.infeasible) ++result->infeasible;
    if (t.check.left_map) ++result->left_map;
  }
  if (t.success)
    ++result->successes;
  else
    ++result->failures[t.failure];
}

}  // namespace

sim::World trial_world(const PlanningResult& result, int trial) {
  return sim::build_world(result.world, result.options.seed + static_cast<std::uint64_t>(trial));
}

PlanningResult run_planning(const PlanningOptions& options) {
  if (options.planner != "proposed" && options.planner != "previous") {
    throw Error("bench planning: --planner '" + options.planner + "': must be 'proposed' or 'previous'");
  }
  if (options.trials < 1) throw Error("bench planning: trials must be at least 1");
  if (!(options.esdf_resolution_m >= 0.02 && options.esdf_resolution_m <= 1.0)) {
    throw Error("bench planning: ESDF resolution must be in [0.02, 1] m");
  }
  const auto t_run = Clock::now();
  PlanningResult result;
  result.options = options;
  result.world_file = options.world                ? options.world->path
                      : options.world_file.empty() ? default_world_file()
                                                   : options.world_file;
  result.world = options.world ? *options.world : sim::parse_world_file(result.world_file);
  const sim::WorldInfo& info = result.world.info;
  if (!info.start_xy_m || !info.goal_xy_m) {
    throw Error("bench planning: world file " + result.world_file + " has no start_xy_m and goal_xy_m");
  }
  result.ceiling_m = info.ceiling_m;

  const model::VehicleParams vehicle = model::load_vehicle_params(TABV_SOURCE_DIR "/config/vehicle.yaml");
  planner::PlannerLimits limits;  // the planner component's defaults
  limits.max_flight_height_m = info.ceiling_m - limits.ground_height_m;
  planner::SearchParams search;  // the planner component's defaults
  if (options.search_time_budget_s) search.max_time_s = *options.search_time_budget_s;
  // The planner under test and, with compare_with_proposed, the proposed planner on the same
  // trials and ESDFs (the table's comparison column). The same limits, front end, verification,
  // retries and check for both: only the back end differs (tabv/baseline/previous_planner.hpp).
  auto make = [&](const std::string& name) {
    return name == "previous"
               ? baseline::make_previous_planner(limits, search, planner::RefinerOptions(), planner::VerifyParams(),
                                                 planner::RetryParams(), vehicle, baseline::PreviousPlannerParams())
               : planner::Planner(limits, search, planner::RefinerOptions(), planner::VerifyParams(),
                                  planner::RetryParams(), vehicle);
  };
  const planner::Planner planner = make(options.planner);
  std::optional<planner::Planner> other;
  if (options.compare_with_proposed && options.planner != "proposed") {
    other.emplace(make("proposed"));
    result.comparison = std::make_shared<PlanningResult>();
    result.comparison->options = options;
    result.comparison->options.planner = "proposed";
    result.comparison->options.compare_with_proposed = false;
    result.comparison->options.dump_dir.clear();
    result.comparison->world_file = result.world_file;
    result.comparison->world = result.world;
    result.comparison->ceiling_m = result.ceiling_m;
  }
  result.search_time_budget_s = search.max_time_s;
  CheckParams check = options.check;
  check.max_speed_mps = limits.max_speed_mps;
  check.max_accel_mps2 = limits.max_accel_mps2;
  check.max_heading_rate_radps = limits.max_heading_rate_radps;
  check.max_heading_accel_radps2 = limits.max_heading_accel_radps2;
  check.vehicle_radius_m = limits.vehicle_radius_m;
  check.ground_body_height_m = planner.ground_body_height_m();
  result.options.check = check;

  if (!options.dump_dir.empty()) std::filesystem::create_directories(options.dump_dir);

  mapping::EsdfOptions esdf_options;
  esdf_options.max_distance_m = options.esdf_max_distance_m;
  const Eigen::Vector2d start_xy = *info.start_xy_m, goal_xy = *info.goal_xy_m;
  const double heading = std::atan2(goal_xy.y() - start_xy.y(), goal_xy.x() - start_xy.x());

  for (int i = 0; i < options.trials; ++i) {
    PlanningTrial t;
    t.index = i;
    t.seed = options.seed + static_cast<std::uint64_t>(i);
    const sim::World world = sim::build_world(result.world, t.seed);
    t.start_W = Eigen::Vector3d(start_xy.x(), start_xy.y(), check.ground_body_height_m);
    t.goal_W = Eigen::Vector3d(goal_xy.x(), goal_xy.y(), check.ground_body_height_m);
    try {
      const auto t0 = Clock::now();
      auto esdf = std::make_shared<mapping::Esdf>(mapping::Esdf::from_world(
          world, Eigen::Vector3d(info.bounds.min_xy_m.x(), info.bounds.min_xy_m.y(), limits.ground_height_m),
          Eigen::Vector3d(info.bounds.max_xy_m.x(), info.bounds.max_xy_m.y(), info.ceiling_m),
          options.esdf_resolution_m, esdf_options));
      t.esdf_ms = ms_since(t0);
      const planner::EsdfField field(esdf);

      planner::StartState start;
      start.p_W = t.start_W;
      start.heading_rad = heading;
      start.mode = planner::Mode::kTerrestrial;
      planner::Goal goal;
      goal.p_W = t.goal_W;
      goal.heading_rad = heading;
      goal.mode = planner::GoalMode::kTerrestrial;
      PlanningTrial o = t;
      plan_trial(planner, start, goal, field, world, check, &t);
      if (other) {
        plan_trial(*other, start, goal, field, world, check, &o);
        count_trial(o, result.comparison.get());
        result.comparison->trials.push_back(std::move(o));
      }
    } catch (const std::exception& e) {
      t.success = false;
      t.failure = "exception";
      t.detail = e.what();
    }
    count_trial(t, &result);

    if (!options.dump_dir.empty()) {
      nlohmann::json dump;
      dump["world_file"] = result.world_file;
      dump["world"] = world_to_json(world, t.seed);
      dump["start_W"] = vec(t.start_W);
      dump["goal_W"] = vec(t.goal_W);
      dump["heading_rad"] = heading;
      dump["result"] = trial_json(t);
      nlohmann::json path = nlohmann::json::array();
      for (const planner::PathPoint& pp : t.path) {
        path.push_back({{"p_W", vec(pp.p_W)}, {"mode", model::ToString(pp.mode)}, {"duration_s", pp.duration_s}});
      }
      dump["path"] = path;
      dump["trajectory"] = t.trajectory ? trajectory_to_json(*t.trajectory) : nlohmann::json();
      char name[64];
      std::snprintf(name, sizeof name, "trial_%04d_seed_%llu.json", i, static_cast<unsigned long long>(t.seed));
      const std::string file = (std::filesystem::path(options.dump_dir) / name).string();
      std::ofstream f(file);
      f << dump.dump(1) << "\n";
      if (!f) throw Error("bench planning: cannot write " + file);
    }
    result.trials.push_back(std::move(t));
    if (options.progress) options.progress(i, options.trials, result.trials.back());
  }
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - t_run).count();
  if (result.comparison) result.comparison->wall_time_s = result.wall_time_s;
  return result;
}

nlohmann::json to_json(const PlanningResult& result) {
  std::vector<double> fe, be, total, fe_ok, be_ok, total_ok, esdf;
  double length = 0.0, flight = 0.0;
  for (const PlanningTrial& t : result.trials) {
    if (t.failure == "exception") continue;
    fe.push_back(t.frontend_ms);
    be.push_back(t.backend_ms);
    total.push_back(t.total_ms);
    esdf.push_back(t.esdf_ms);
    if (t.success) {
      fe_ok.push_back(t.frontend_ms);
      be_ok.push_back(t.backend_ms);
      total_ok.push_back(t.total_ms);
      length += t.check.length_m;
      flight += t.check.length_m > 0 ? t.check.flight_length_m / t.check.length_m : 0.0;
    }
  }
  const int n = static_cast<int>(result.trials.size());
  const int ok = result.successes;
  nlohmann::json j;
  j["planner"] = result.options.planner;
  j["world_file"] = result.world_file;
  j["seed"] = result.options.seed;
  j["trials"] = n;
  j["successes"] = ok;
  j["success_rate"] = n > 0 ? static_cast<double>(ok) / n : 0.0;
  j["mean_length_m"] = ok > 0 ? length / ok : 0.0;
  j["mean_flight_fraction"] = ok > 0 ? flight / ok : 0.0;
  j["frontend_ms"] = stats_json(stats(fe));
  j["backend_ms"] = stats_json(stats(be));
  j["total_ms"] = stats_json(stats(total));
  j["successful_trials_ms"] = {{"frontend", stats_json(stats(fe_ok))},
                               {"backend", stats_json(stats(be_ok))},
                               {"total", stats_json(stats(total_ok))}};
  j["esdf_build_ms"] = stats_json(stats(esdf));
  j["infeasible"] = result.infeasible;
  j["left_map"] = result.left_map;
  j["collisions"] = result.collisions;
  j["failures"] = result.failures;
  j["wall_time_s"] = result.wall_time_s;
  const CheckParams& c = result.options.check;
  j["settings"] = {{"esdf_resolution_m", result.options.esdf_resolution_m},
                   {"esdf_max_distance_m", result.options.esdf_max_distance_m},
                   {"check_period_s", c.check_period_s},
                   {"limit_tolerance", c.limit_tolerance},
                   {"ground_height_tolerance_m", c.ground_height_tolerance_m},
                   {"strict_map", c.strict_map},
                   {"vehicle_radius_m", c.vehicle_radius_m},
                   {"max_speed_mps", c.max_speed_mps},
                   {"max_accel_mps2", c.max_accel_mps2},
                   {"max_heading_rate_radps", c.max_heading_rate_radps},
                   {"max_heading_accel_radps2", c.max_heading_accel_radps2},
                   {"ceiling_m", result.ceiling_m},
                   {"search_time_budget_s", result.search_time_budget_s}};
  j["notes"] =
      "frontend_ms/backend_ms are the PlanResult's own search and refinement times summed over the planner's "
      "attempts; total_ms is the wall time of Planner::Plan (search, refinement, verification, retries); the "
      "three are over every trial that reached the planner, successful_trials_ms over the successes only. "
      "Lengths and flight fractions (of length) are over successes. collisions and infeasible count returned "
      "trajectories that the independent check on the true world rejected (obstacle/ground; limits at "
      "limit_tolerance x, ground height; the map too with strict_map); left_map counts returned trajectories that "
      "leave the world's xy bounds or rise above its ceiling (not a failure unless strict_map); failures counts every "
      "failed trial by its first reason.";
  nlohmann::json per = nlohmann::json::array();
  for (const PlanningTrial& t : result.trials) per.push_back(trial_json(t));
  j["per_trial"] = per;
  if (result.comparison) {
    nlohmann::json other = to_json(*result.comparison);
    other.erase("per_trial");
    other.erase("settings");
    other.erase("notes");
    j["proposed"] = other;
  }
  return j;
}

std::string trial_svg(const sim::World& world, const PlanningTrial& trial) {
  const sim::WorldInfo& info = world.info();
  const double scale = 16.0;  // px per m
  const double margin = 20.0;
  const Eigen::Vector2d lo = info.bounds.min_xy_m, hi = info.bounds.max_xy_m;
  const double w = (hi.x() - lo.x()) * scale + 2 * margin, h = (hi.y() - lo.y()) * scale + 2 * margin + 40;
  auto X = [&](double x) { return margin + (x - lo.x()) * scale; };
  auto Y = [&](double y) { return margin + (hi.y() - y) * scale; };  // y up
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w
    << " " << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << w << "\" height=\"" << h << "\" fill=\"white\"/>\n";
  s << "<rect x=\"" << X(lo.x()) << "\" y=\"" << Y(hi.y()) << "\" width=\"" << (hi.x() - lo.x()) * scale
    << "\" height=\"" << (hi.y() - lo.y()) * scale << "\" fill=\"#fafafa\" stroke=\"#888\"/>\n";
  for (const sim::Obstacle& o : world.obstacles()) {
    const char* fill = o.kind == sim::Obstacle::Kind::kTallPillar  ? "#555555"
                       : o.kind == sim::Obstacle::Kind::kLowPillar ? "#9ccc65"
                       : o.kind == sim::Obstacle::Kind::kFence     ? "#ff8f00"
                                                                   : "#90a4ae";
    if (o.shape == sim::Obstacle::Shape::kCylinder) {
      s << "<circle cx=\"" << X(o.center_xy_m.x()) << "\" cy=\"" << Y(o.center_xy_m.y()) << "\" r=\""
        << o.radius_m * scale << "\" fill=\"" << fill << "\"/>\n";
    } else {
      const double deg = -o.yaw_rad * 180.0 / 3.14159265358979323846;
      s << "<rect x=\"" << -o.half_size_xy_m.x() * scale << "\" y=\"" << -o.half_size_xy_m.y() * scale << "\" width=\""
        << 2 * o.half_size_xy_m.x() * scale << "\" height=\"" << 2 * o.half_size_xy_m.y() * scale << "\" fill=\""
        << fill << "\" transform=\"translate(" << X(o.center_xy_m.x()) << " " << Y(o.center_xy_m.y()) << ") rotate("
        << deg << ")\"/>\n";
    }
  }
  if (trial.path.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#7e57c2\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\" points=\"";
    for (const planner::PathPoint& p : trial.path) s << X(p.p_W.x()) << "," << Y(p.p_W.y()) << " ";
    s << "\"/>\n";
  }
  if (trial.trajectory) {
    const model::Trajectory& traj = *trial.trajectory;
    const double dt = 0.05;
    const int n = std::max(2, static_cast<int>(std::ceil(traj.duration_s() / dt)) + 1);
    Eigen::Vector3d d[5];
    int k = 0;
    while (k < n - 1) {
      const double t0 = traj.duration_s() * k / (n - 1);
      const model::Mode mode = traj.mode_at(t0);
      s << "<polyline fill=\"none\" stroke-width=\"2.5\" stroke=\""
        << (mode == model::Mode::kAerial ? "#1e88e5" : "#e53935") << "\" points=\"";
      for (; k < n; ++k) {
        const double t = traj.duration_s() * k / (n - 1);
        traj.flat_derivatives(t, d);
        s << X(d[0].x()) << "," << Y(d[0].y()) << " ";
        if (k > 0 && traj.mode_at(t) != mode) break;  // the next run starts at this sample
      }
      s << "\"/>\n";
      if (k >= n) break;
    }
  }
  s << "<circle cx=\"" << X(trial.start_W.x()) << "\" cy=\"" << Y(trial.start_W.y())
    << "\" r=\"5\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
  s << "<circle cx=\"" << X(trial.goal_W.x()) << "\" cy=\"" << Y(trial.goal_W.y()) << "\" r=\"5\" fill=\"black\"/>\n";
  const double ly = h - 24;
  std::ostringstream title;
  title << "seed " << trial.seed << ": " << (trial.success ? "success" : "failure (" + trial.failure + ")");
  if (trial.trajectory) {
    title << fmt(", length %.1f m, flight %.0f %% of length, %.1f s", trial.check.length_m,
                 trial.check.length_m > 0 ? 100.0 * trial.check.flight_length_m / trial.check.length_m : 0.0,
                 trial.check.duration_s);
  }
  title << fmt(" | front end %.1f ms, back end %.1f ms, %.0f attempt(s)", trial.frontend_ms, trial.backend_ms,
               trial.attempts);
  s << "<text x=\"" << margin << "\" y=\"" << ly << "\">" << title.str() << "</text>\n";
  s << "<text x=\"" << margin << "\" y=\"" << ly + 16
    << "\"><tspan fill=\"#e53935\">&#9632; terrestrial</tspan>  <tspan fill=\"#1e88e5\">&#9632; aerial</tspan>  "
       "<tspan fill=\"#7e57c2\">- - front-end path</tspan>  <tspan fill=\"#555\">&#9632; tall pillar</tspan>  "
       "<tspan fill=\"#9ccc65\">&#9632; low pillar</tspan>  <tspan fill=\"#ff8f00\">&#9632; fence</tspan>  "
       "&#9675; start  &#9679; goal</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string summary_table(const PlanningResult& result) {
  // Columns: this run, the comparison (the proposed planner on the same trials) if any, the paper.
  std::vector<const PlanningResult*> runs{&result};
  if (result.comparison) runs.push_back(result.comparison.get());
  std::vector<nlohmann::json> js;
  for (const PlanningResult* r : runs) js.push_back(to_json(*r));
  auto row = [&](const std::string& metric,
                 const std::function<std::string(const nlohmann::json&, const PlanningResult&)>& cell,
                 const std::string& paper) {
    std::string line = "| " + metric + " |";
    for (std::size_t k = 0; k < runs.size(); ++k) line += " " + cell(js[k], *runs[k]) + " |";
    return line + " " + paper + " |\n";
  };
  auto st = [](const char* key) {
    return [key](const nlohmann::json& j, const PlanningResult&) {
      const auto& s = j[key];
      return fmt("mean %.1f, median %.1f, p95 %.1f ms", s["mean"].get<double>(), s["median"].get<double>(),
                 s["p95"].get<double>());
    };
  };
  std::ostringstream o;
  o << "| metric |";
  for (const PlanningResult* r : runs) o << " " << r->options.planner << " (" << r->trials.size() << " trials) |";
  o << " paper (Sec. VI-C, Fig. 8, i7-10700) |\n|---|";
  for (std::size_t k = 0; k < runs.size(); ++k) o << "---|";
  o << "---|\n";
  o << row(
      "success rate",
      [](const nlohmann::json& j, const PlanningResult&) {
        return fmt("%.1f %%", 100.0 * j["success_rate"].get<double>(), 0, 0);
      },
      "94 %");
  o << row(
      "mean length",
      [](const nlohmann::json& j, const PlanningResult&) {
        return fmt("%.1f m", j["mean_length_m"].get<double>(), 0, 0);
      },
      "76.8 m");
  o << row(
      "mean flight fraction (of length)",
      [](const nlohmann::json& j, const PlanningResult&) {
        return fmt("%.2f", j["mean_flight_fraction"].get<double>(), 0, 0);
      },
      "-");
  o << row("front end", st("frontend_ms"), "14.6 ms");
  o << row("back end", st("backend_ms"), "70.8 ms");
  o << row("total (Plan)", st("total_ms"), "-");
  o << row(
      "collisions / infeasible",
      [](const nlohmann::json&, const PlanningResult& r) {
        return std::to_string(r.collisions) + " / " + std::to_string(r.infeasible);
      },
      "-");
  o << row(
      std::string("left the map (") + (result.options.check.strict_map ? "a failure" : "flag only") + ")",
      [](const nlohmann::json&, const PlanningResult& r) { return std::to_string(r.left_map); }, "-");
  std::map<std::string, int> kinds;
  for (const PlanningResult* r : runs)
    for (const auto& [kind, count] : r->failures) kinds[kind] += count;
  for (const auto& [kind, unused] : kinds) {
    (void)unused;
    o << row(
        "failure: " + kind,
        [kind = kind](const nlohmann::json&, const PlanningResult& r) {
          const auto it = r.failures.find(kind);
          return std::to_string(it == r.failures.end() ? 0 : it->second);
        },
        "");
  }
  o << fmt("| wall time | %.1f s |", result.wall_time_s, 0, 0);
  for (std::size_t k = 1; k < runs.size(); ++k) o << " (one run for both) |";
  o << " |\n";
  return o.str();
}

}  // namespace tabv::bench
