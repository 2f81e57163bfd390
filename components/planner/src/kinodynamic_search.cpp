// Hybrid-state A* with terrestrial unicycle (eq. 15) and aerial double-integrator (eq. 16) primitives.
#include "tabv/planner/kinodynamic_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace tabv::planner {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

std::vector<double> Levels(int n, double max) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out[static_cast<std::size_t>(k)] = -max + 2.0 * max * k / (n - 1);
  return out;
}

struct Node {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  double heading = 0.0;
  double speed = 0.0;  // signed, terrestrial
  Mode mode = Mode::kTerrestrial;
  Mode piece_mode = Mode::kTerrestrial;
  int direction = 1;
  double duration = 0.0;
  double g = 0.0;
  double flight_time = 0.0;
  int parent = -1;
  bool closed = false;
};

struct Key {
  int x, y, z, yaw, speed, mode;
  bool operator==(const Key& o) const {
    return x == o.x && y == o.y && z == o.z && yaw == o.yaw && speed == o.speed && mode == o.mode;
  }
};
struct KeyHash {
  // The fields folded into one word and mixed (splitmix64's finaliser): the multiply-xor of the
  // fields alone left long bucket chains in the closed set's table.
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = static_cast<std::uint32_t>(k.x);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.y);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<std::uint32_t>(k.z);
    h = h * 0x9E3779B97F4A7C15ull + (static_cast<std::uint32_t>(k.yaw) << 8 ^ static_cast<std::uint32_t>(k.speed) << 1 ^
                                     static_cast<std::uint32_t>(k.mode));
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
};

struct OpenEntry {
  double f;
  int index;
  bool operator>(const OpenEntry& o) const { return f > o.f; }
};

}  // namespace

const char* ToString(SearchStatus status) {
  switch (status) {
    case SearchStatus::kSuccess:
      return "success";
    case SearchStatus::kEmptyMap:
      return "empty_map";
    case SearchStatus::kInvalidStart:
      return "invalid_start";
    case SearchStatus::kInvalidGoal:
      return "invalid_goal";
    case SearchStatus::kStartOutsideMap:
      return "start_outside_map";
    case SearchStatus::kGoalOutsideMap:
      return "goal_outside_map";
    case SearchStatus::kStartInCollision:
      return "start_in_collision";
    case SearchStatus::kGoalInCollision:
      return "goal_in_collision";
    case SearchStatus::kNoPath:
      return "no_path";
    case SearchStatus::kExpansionLimit:
      return "expansion_limit";
    case SearchStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

KinodynamicSearch::KinodynamicSearch(const SearchParams& params, const PlannerLimits& limits,
                                     const model::VehicleParams& vehicle, std::function<double()> now_s)
    : params_(params),
      limits_(limits),
      ground_z_(limits.ground_height_m + vehicle.contact_height_m()),
      now_s_(std::move(now_s)) {
  std::string error;
  if (!params_.IsValid(&error)) throw std::invalid_argument("KinodynamicSearch: SearchParams." + error);
  if (!limits_.IsValid(&error)) throw std::invalid_argument("KinodynamicSearch: PlannerLimits." + error);
  if (!now_s_) {
    now_s_ = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  }
}

Vec3 KinodynamicSearch::SearchStart(const StartState& start) const {
  Vec3 p = start.p_W;
  if (start.mode == Mode::kTerrestrial) {
    p.z() = ground_z_;
  } else if (p.allFinite()) {
    // Within start_band_tolerance_m of the band: its nearest height inside (else left outside, refused).
    const double z_max = limits_.ground_height_m + limits_.max_flight_height_m;
    const double tol = params_.start_band_tolerance_m;
    if ((p.z() < ground_z_ && p.z() >= ground_z_ - tol) || (p.z() > z_max && p.z() <= z_max + tol)) {
      p.z() = std::clamp(p.z(), ground_z_, z_max);
    }
  }
  return p;
}

SearchStatus KinodynamicSearch::CheckInput(const StartState& start, const Goal& goal, const DistanceField* field,
                                           std::string* message) const {
  auto fail = [message](SearchStatus s, const std::string& m) {
    if (message != nullptr) *message = m;
    return s;
  };
  if (field == nullptr || field->bounds().isEmpty()) return fail(SearchStatus::kEmptyMap, "no map (empty bounds)");
  if (!start.p_W.allFinite() || !std::isfinite(start.heading_rad) || !std::isfinite(start.speed_mps) ||
      !start.v_W.allFinite() || !start.a_W.allFinite()) {
    return fail(SearchStatus::kInvalidStart, "start state is not finite");
  }
  if (!goal.p_W.allFinite()) return fail(SearchStatus::kInvalidGoal, "goal position is not finite");
  if (goal.mode != GoalMode::kAerial && !std::isfinite(goal.heading_rad)) {
    return fail(SearchStatus::kInvalidGoal, "goal heading is not finite (required for a terrestrial arrival)");
  }
  const Eigen::AlignedBox3d box = field->bounds();
  const Vec3 ps = SearchStart(start);
  Vec3 pg = goal.p_W;
  if (goal.mode == GoalMode::kTerrestrial) pg.z() = ground_z_;
  const double z_max = limits_.ground_height_m + limits_.max_flight_height_m;
  auto inside = [&](const Vec3& p) { return box.contains(p) && p.z() >= ground_z_ - 1e-9 && p.z() <= z_max; };
  std::ostringstream s;
  if (!inside(ps)) {
    s << "start " << ps.transpose() << " is outside the map or the flight band";
    return fail(SearchStatus::kStartOutsideMap, s.str());
  }
  if (!inside(pg)) {
    s << "goal " << pg.transpose() << " is outside the map or the flight band";
    return fail(SearchStatus::kGoalOutsideMap, s.str());
  }
  // Closer than the radius but not than escape_min_clearance_m: planned from (the search's
  // escape rule below).
  const double ds = field->distance(ps);
  if (ds < limits_.escape_min_clearance_m) {
    s << "start is " << ds << " m from an obstacle (vehicle radius " << limits_.vehicle_radius_m
      << " m, escape from at least " << limits_.escape_min_clearance_m << " m)";
    return fail(SearchStatus::kStartInCollision, s.str());
  }
  const double dg = field->distance(pg);
  if (dg < limits_.vehicle_radius_m) {
    s << "goal is " << dg << " m from an obstacle (vehicle radius " << limits_.vehicle_radius_m << " m)";
    return fail(SearchStatus::kGoalInCollision, s.str());
  }
  return SearchStatus::kSuccess;
}

SearchSummary KinodynamicSearch::Search(const StartState& start, const Goal& goal, const DistanceField* field) const {
  const double t0 = now_s_();
  SearchSummary summary;
  summary.status = CheckInput(start, goal, field, &summary.message);
  if (summary.status != SearchStatus::kSuccess) {
    summary.time_s = now_s_() - t0;
    return summary;
  }
  const Eigen::AlignedBox3d box = field->bounds();
  const double tau = params_.primitive_duration_s;
  const double vmax = params_.limit_fraction * limits_.max_speed_mps;
  const double amax = params_.limit_fraction * limits_.max_accel_mps2;
  const double z_max = limits_.ground_height_m + limits_.max_flight_height_m;
  const double res = params_.position_resolution_m;
  const int checks = params_.collision_checks_per_primitive;
  const std::vector<double> accels = Levels(params_.accel_levels, amax);
  const std::vector<double> yaw_rates =
      Levels(params_.yaw_rate_levels, params_.limit_fraction * limits_.max_heading_rate_radps);
  const std::vector<double> aerial = Levels(params_.aerial_accel_levels, amax);

  Vec3 goal_p = goal.p_W;
  if (goal.mode == GoalMode::kTerrestrial) goal_p.z() = ground_z_;

  std::vector<Node> nodes;
  nodes.reserve(static_cast<std::size_t>(std::min(params_.max_expansions, 4096)) * 8);
  std::unordered_map<Key, int, KeyHash> best;
  best.reserve(nodes.capacity());
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<OpenEntry>> open;

  auto key_of = [&](const Node& n) {
    Key k{static_cast<int>(std::floor(n.p.x() / res)), static_cast<int>(std::floor(n.p.y() / res)), 0, 0, 0,
          n.mode == Mode::kTerrestrial ? 0 : 1};
    if (n.mode == Mode::kTerrestrial) {
      k.yaw = static_cast<int>(std::floor((WrapAngle(n.heading) + kPi) / params_.yaw_resolution_rad));
      k.speed = static_cast<int>(std::lround(n.speed / params_.speed_resolution_mps));
    } else {
      k.z = static_cast<int>(std::floor(n.p.z() / res));
    }
    return k;
  };
  // Obstacle-aware 2-D cost-to-go (Dijkstra from the goal on an 8-connected grid, Dolgov et al.
  // 2008's "holonomic with obstacles" heuristic extended to flight): driving cells cost
  // distance / v_max; cells blocked on the ground cost (1 + aerial_cost_per_s) / v_max per metre,
  // plus their climb (the lowest clear height) up and down at that rate, plus takeoff_cost_s where
  // the flight begins; cells blocked up to the top of the band are walls. A cell's rate is computed
  // when Dijkstra first reaches it, and Dijkstra stops once it has settled every cell up to
  // heuristic_extent times the start's cost-to-go: a cell left unsettled costs at least that, which
  // is then its bound. Nodes use the larger of the grid value and the straight-line bound.
  const double hr = params_.heuristic_resolution_m;
  const Eigen::Vector3d lo = box.min(), hi = box.max();
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / hr)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / hr)));
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> h2d(cells, kInf);
  std::vector<char> settled(cells, 0);
  std::vector<double> cell_rate(cells, std::numeric_limits<double>::quiet_NaN());  // NaN: not computed
  std::vector<double> cell_climb(cells, 0.0);  // height above the ground body height a flight needs
  double unsettled_bound = kInf;               // cost-to-go of every cell Dijkstra did not settle
  auto cell_of = [&](const Vec3& p) {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() - lo.x()) / hr)), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y() - lo.y()) / hr)), 0, ny - 1);
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  };
  const double heuristic_t0 = now_s_();
  {
    const double z_fly = std::min(z_max, hi.z()) - limits_.vehicle_radius_m;
    const double climb_step = std::max(hr, limits_.safety_distance_m);
    const double drive_rate = 1.0 / vmax, fly_rate = (1.0 + params_.aerial_cost_per_s) / vmax;
    auto rate_of = [&](std::size_t c) {
      if (!std::isnan(cell_rate[c])) return cell_rate[c];
      const double x = lo.x() + (static_cast<double>(c % static_cast<std::size_t>(nx)) + 0.5) * hr;
      const double y = lo.y() + (static_cast<double>(c / static_cast<std::size_t>(nx)) + 0.5) * hr;
      cell_rate[c] = drive_rate;
      if (field->distance(Vec3(x, y, ground_z_)) >= limits_.safety_distance_m) return cell_rate[c];
      // Blocked at the top of the band too: a wall.
      if (field->distance(Vec3(x, y, z_fly)) < limits_.vehicle_radius_m) {
        cell_rate[c] = kInf;
        return cell_rate[c];
      }
      // The lowest height clear by d_s, else the top of the band. d changes by at most the height
      // step, so from d(z) < d_s the next candidate is at least d_s - d(z) higher.
      double z = ground_z_ + climb_step;
      while (z < z_fly) {
        const double d = field->distance(Vec3(x, y, z));
        if (d >= limits_.safety_distance_m) break;
        z += std::max(climb_step, limits_.safety_distance_m - d);
      }
      cell_rate[c] = fly_rate;
      cell_climb[c] = std::min(z, z_fly) - ground_z_;
      return cell_rate[c];
    };
    const std::size_t goal_cell = cell_of(goal_p), start_cell = cell_of(start.p_W);
    // Dial's bucket queue: every edge costs at least hr / v_max = the bucket width, so a cell's
    // successors always land in a later bucket and the cells of one bucket can be settled in any
    // order (exact Dijkstra, O(1) per push and pop).
    const double bucket_width = hr * drive_rate;
    std::vector<std::vector<std::size_t>> buckets(1, std::vector<std::size_t>{goal_cell});
    h2d[goal_cell] = 0.0;
    const double diagonal = std::sqrt(2.0) * hr;
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      if (settled[start_cell] && static_cast<double>(b) * bucket_width > params_.heuristic_extent * h2d[start_cell]) {
        unsettled_bound = static_cast<double>(b) * bucket_width;
        break;
      }
      for (std::size_t n = 0; n < buckets[b].size(); ++n) {
        const std::size_t index = buckets[b][n];
        if (settled[index]) continue;
        settled[index] = 1;
        const double cost = h2d[index];
        const int ix = static_cast<int>(index % static_cast<std::size_t>(nx));
        const int iy = static_cast<int>(index / static_cast<std::size_t>(nx));
        const double rate_here = rate_of(index);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int jx = ix + dx, jy = iy + dy;
            if ((dx == 0 && dy == 0) || jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
            const std::size_t j =
                static_cast<std::size_t>(jy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(jx);
            if (settled[j]) continue;
            const double rate_next = rate_of(j);
            if (!std::isfinite(rate_next)) continue;
            // Leaving a flown stretch towards the start means a takeoff there (searching backwards).
            const bool takeoff = rate_here > drive_rate && rate_next <= drive_rate;
            const double climb = std::abs(cell_climb[j] - cell_climb[index]);
            const double next = cost + 0.5 * (rate_here + rate_next) * (dx != 0 && dy != 0 ? diagonal : hr) +
                                climb * fly_rate + (takeoff ? params_.takeoff_cost_s : 0.0);
            if (next < h2d[j]) {
              h2d[j] = next;
              const std::size_t nb = static_cast<std::size_t>(next / bucket_width);
              if (nb >= buckets.size()) buckets.resize(nb + 1);
              buckets[nb].push_back(j);
            }
          }
        }
      }
      std::vector<std::size_t>().swap(buckets[b]);
    }
  }
  summary.heuristic_time_s = now_s_() - heuristic_t0;
  auto heuristic = [&](const Node& n) {
    const double straight = (goal_p - n.p).norm() / vmax;
    const std::size_t c = cell_of(n.p);
    double grid = h2d[c];
    if (!settled[c]) {
      // Beyond the extent: at least the bound; a wall cell (or one cut off) stays prohibitive.
      grid = std::isfinite(unsettled_bound) && cell_rate[c] != kInf ? unsettled_bound : kInf;
    }
    return params_.heuristic_weight * (std::isfinite(grid) ? std::max(straight, grid - hr / vmax) : 1e6 + straight);
  };
  auto is_goal = [&](const Node& n) {
    // A terrestrial arrival is driven (the last primitive on the ground, not a touchdown).
    const bool terrestrial_ok =
        goal.mode != GoalMode::kAerial && n.mode == Mode::kTerrestrial && n.piece_mode == Mode::kTerrestrial &&
        (n.p - goal_p).head<2>().norm() <= params_.goal_tolerance_m &&
        std::abs(WrapAngle(n.heading - goal.heading_rad)) <= params_.goal_heading_tolerance_rad &&
        std::abs(n.speed) <= 0.5 * vmax;
    const bool aerial_ok = goal.mode != GoalMode::kTerrestrial && n.mode == Mode::kAerial &&
                           (n.p - goal.p_W).norm() <= params_.goal_tolerance_m && n.v.norm() <= 0.5 * vmax;
    return terrestrial_ok || aerial_ok;
  };
  // Samples of a primitive must stay in the map, the flight band and at least `clearance` from obstacles.
  auto in_band = [&](const Vec3& p) { return box.contains(p) && p.z() >= ground_z_ - 1e-6 && p.z() <= z_max; };
  // Collision check of the samples along one primitive. The field changes by at most |p - q|_1
  // (DistanceField's contract), so a sample within L1 distance d(anchor) - clearance of the last
  // queried point (the anchor; first the node itself) is clear without a query.
  struct Walk {
    Vec3 anchor;
    double margin;  // d(anchor) - clearance
  };
  auto clear = [&](Walk* walk, const Vec3& p, double clearance) {
    if (!in_band(p)) return false;
    if ((p - walk->anchor).lpNorm<1>() <= walk->margin) return true;
    const double d = field->distance(p);
    walk->anchor = p;
    walk->margin = d - clearance;
    return d >= clearance;
  };
  Node root;
  root.mode = start.mode;
  root.piece_mode = start.mode;
  root.p = SearchStart(start);
  root.heading = start.heading_rad;
  if (start.mode == Mode::kTerrestrial) {
    root.p.z() = ground_z_;
    root.speed = std::clamp(start.speed_mps, limits_.allow_reverse ? -vmax : 0.0, vmax);
    root.v = root.speed * Vec3(std::cos(root.heading), std::sin(root.heading), 0.0);
    root.direction = root.speed < 0.0 ? -1 : 1;
  } else {
    root.v = start.v_W;
  }
  nodes.push_back(root);
  best[key_of(root)] = 0;
  open.push({heuristic(root), 0});

  // Adds a successor (lazy decrease-key: a better node replaces the cell's entry).
  auto push = [&](Node&& n, int parent_index, const Key& parent_key) {
    const Key k = key_of(n);
    if (k == parent_key) return;  // no progress out of the parent's cell
    const int index = static_cast<int>(nodes.size());
    const auto [it, inserted] = best.try_emplace(k, index);
    if (!inserted) {
      const Node& old = nodes[static_cast<std::size_t>(it->second)];
      if (old.closed || old.g <= n.g) return;
      it->second = index;
    }
    n.parent = parent_index;
    nodes.push_back(std::move(n));
    open.push({nodes.back().g + heuristic(nodes.back()), index});
    ++summary.generated_nodes;
  };

  // Aerial double-integrator primitive (eq. 16) from (p, v) with acceleration a.
  // from_node: the walk's state at the node (its own distance).
  auto aerial_primitive = [&](const Node& from, const Vec3& v0, const Vec3& a, double clearance, const Walk& from_node,
                              Node* out) {
    Walk walk = from_node;
    for (int k = 1; k <= checks; ++k) {
      const double t = tau * k / checks;
      if (!clear(&walk, from.p + v0 * t + 0.5 * a * t * t, clearance)) return false;
    }
    out->p = from.p + v0 * tau + 0.5 * a * tau * tau;
    out->v = v0 + a * tau;
    if (out->v.norm() > vmax) return false;
    out->mode = Mode::kAerial;
    out->piece_mode = Mode::kAerial;
    out->direction = 1;
    out->duration = tau;
    out->heading = out->v.head<2>().norm() > 0.05 ? std::atan2(out->v.y(), out->v.x()) : from.heading;
    return true;
  };

  int expansions = 0;
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    Node current = nodes[static_cast<std::size_t>(top.index)];
    const Key current_key = key_of(current);
    if (current.closed) continue;
    if (const auto it = best.find(current_key); it == best.end() || it->second != top.index) continue;
    nodes[static_cast<std::size_t>(top.index)].closed = true;
    if (is_goal(current)) {
      // Path from the root to this node.
      std::vector<int> chain;
      for (int i = top.index; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) chain.push_back(i);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const Node& n = nodes[static_cast<std::size_t>(*it)];
        PathPoint pt;
        pt.p_W = n.p;
        pt.v_W = n.v;
        pt.heading_rad = n.heading;
        pt.speed_mps = n.speed;
        pt.mode = n.mode;
        pt.piece_mode = n.piece_mode;
        pt.direction = n.direction;
        pt.duration_s = n.duration;
        if (!summary.path.empty()) summary.length_m += (pt.p_W - summary.path.back().p_W).norm();
        summary.path.push_back(pt);
      }
      summary.status = SearchStatus::kSuccess;
      summary.cost = current.g;
      summary.flight_time_s = current.flight_time;
      summary.expanded_nodes = expansions;
      summary.time_s = now_s_() - t0;
      return summary;
    }
    if (expansions >= params_.max_expansions) {
      summary.status = SearchStatus::kExpansionLimit;
      summary.message = "expansion limit reached";
      break;
    }
    if ((expansions & 255) == 0 && now_s_() - t0 > params_.max_time_s) {
      summary.status = SearchStatus::kTimeLimit;
      summary.message = "time budget exhausted";
      break;
    }
    ++expansions;
    if (current.mode == Mode::kAerial) ++summary.expanded_aerial_nodes;
    const int parent = top.index;
    // The clearance a node's primitives keep. From the start: the radius, so that a start moving
    // towards an obstacle can turn away, or the start's own less kEscapeToleranceM if that is less (the
    // escape of a start closer than the radius). From any other node: d_s, or the node's own
    // clearance if that is less (a node that left a start inside d_s): a path inside d_s may not
    // close in, and need not be out of it after one primitive.
    const double d_current = field->distance(current.p);
    const double clearance = parent == 0 ? std::min(limits_.vehicle_radius_m, d_current - kEscapeToleranceM)
                                         : std::min(limits_.safety_distance_m, d_current);
    const Walk at_current{current.p, d_current - clearance};
    if (current.mode == Mode::kTerrestrial) {
      // ---- terrestrial unicycle primitives (eq. 15) ----
      const double c0 = std::cos(current.heading), s0 = std::sin(current.heading);
      for (double w : yaw_rates) {
        // Heading rotations by half and by one integration step, so that the midpoint headings
        // phi_0 + (k - 1/2) Omega dt need no trigonometry per step.
        const double dt = tau / checks;
        const double ch = std::cos(0.5 * w * dt), sh = std::sin(0.5 * w * dt);
        const double cs = ch * ch - sh * sh, ss = 2.0 * sh * ch;
        for (double a : accels) {
          const double v0 = current.speed;
          // The speed keeps its sign inside a primitive; from rest, a picks the direction.
          double v_lo = 0.0, v_hi = vmax;
          if (v0 < 0.0 || (v0 == 0.0 && a < 0.0)) {
            if (!limits_.allow_reverse) {
              if (v0 == 0.0) continue;
            }
            v_lo = -vmax;
            v_hi = 0.0;
          }
          const double v1 = std::clamp(v0 + a * tau, v_lo, v_hi);
          if (v1 == 0.0 && v0 == 0.0) continue;
          const int eta = (v0 < 0.0 || v1 < 0.0) ? -1 : 1;
          if (w != 0.0 && std::min(std::abs(v0), std::abs(v1)) < params_.min_turn_speed_mps) continue;
          // Total acceleration (longitudinal and centripetal) within a_max.
          const double vpeak = std::max(std::abs(v0), std::abs(v1));
          if (std::hypot(a, vpeak * w) > amax * (1.0 + 1e-9)) continue;
          // Integrate with midpoint steps (heading change per step <= Omega tau / checks); check the
          // field at the end of each. (cm, sm) = (cos, sin) of the step's midpoint heading.
          Vec3 p = current.p;
          double v = v0;
          double cm = c0 * ch - s0 * sh, sm = s0 * ch + c0 * sh;
          Walk walk = at_current;
          bool ok = true;
          for (int k = 1; k <= checks && ok; ++k) {
            const double v_next = std::clamp(v + a * dt, v_lo, v_hi);
            const double v_mid = 0.5 * (v + v_next);
            p.x() += v_mid * cm * dt;
            p.y() += v_mid * sm * dt;
            v = v_next;
            ok = clear(&walk, p, clearance);
            const double c_next = cm * cs - sm * ss;
            sm = sm * cs + cm * ss;
            cm = c_next;
          }
          if (!ok) continue;
          // (cm, sm) is now half a step past the end: rotate back to the final heading.
          const double c_end = cm * ch + sm * sh, s_end = sm * ch - cm * sh;
          const double phi = current.heading + w * tau;
          Node n;
          n.p = p;
          n.heading = phi;
          n.speed = v1;
          n.v = v1 * Vec3(c_end, s_end, 0.0);
          n.mode = Mode::kTerrestrial;
          n.piece_mode = Mode::kTerrestrial;
          n.direction = eta;
          n.duration = tau;
          n.flight_time = current.flight_time;
          n.g = current.g + tau * (1.0 + (eta < 0 ? params_.reverse_cost_per_s : 0.0));
          push(std::move(n), parent, current_key);
        }
      }
      // ---- takeoff: aerial primitives climbing from the driving state ----
      if (current.speed >= 0.0) {
        for (double ax : aerial) {
          for (double ay : aerial) {
            for (double az : aerial) {
              if (az <= 0.0) continue;
              Node n;
              if (!aerial_primitive(current, current.v, Vec3(ax, ay, az), clearance, at_current, &n)) continue;
              n.flight_time = current.flight_time + tau;
              n.g = current.g + tau * (1.0 + params_.aerial_cost_per_s) + params_.takeoff_cost_s;
              push(std::move(n), parent, current_key);
            }
          }
        }
      }
    } else {
      // ---- aerial double-integrator primitives (eq. 16) ----
      for (double ax : aerial) {
        for (double ay : aerial) {
          for (double az : aerial) {
            Node n;
            if (!aerial_primitive(current, current.v, Vec3(ax, ay, az), clearance, at_current, &n)) continue;
            n.flight_time = current.flight_time + tau;
            n.g = current.g + tau * (1.0 + params_.aerial_cost_per_s);
            push(std::move(n), parent, current_key);
          }
        }
      }
      // ---- landing: cubic descent to the ground with v_z = 0 at touchdown ----
      const double height = current.p.z() - ground_z_;
      const Vec3 v_xy(current.v.x(), current.v.y(), 0.0);
      if (height <= params_.max_landing_height_m && v_xy.norm() <= vmax) {
        for (double scale : {1.0, 2.0}) {
          const double T = scale * tau;
          const double D = -height - current.v.z() * T;
          const double c3 = (-current.v.z() * T - 2.0 * D) / (T * T * T);
          const double c2 = (3.0 * D + current.v.z() * T) / (T * T);
          if (std::max(std::abs(2.0 * c2), std::abs(2.0 * c2 + 6.0 * c3 * T)) > amax) continue;
          Walk walk = at_current;
          bool ok = true;
          for (int k = 1; k <= checks && ok; ++k) {
            const double t = T * k / checks;
            Vec3 p = current.p + v_xy * t;
            p.z() = current.p.z() + current.v.z() * t + c2 * t * t + c3 * t * t * t;
            ok = p.z() >= ground_z_ - 1e-6 && clear(&walk, Vec3(p.x(), p.y(), std::max(p.z(), ground_z_)), clearance);
          }
          if (!ok) continue;
          Node n;
          n.p = current.p + v_xy * T;
          n.p.z() = ground_z_;
          const double speed = v_xy.norm();
          n.heading = speed > 0.05 ? std::atan2(v_xy.y(), v_xy.x()) : current.heading;
          n.speed = speed > 0.05 ? speed : 0.0;
          n.v = n.speed * Vec3(std::cos(n.heading), std::sin(n.heading), 0.0);
          n.mode = Mode::kTerrestrial;
          n.piece_mode = Mode::kAerial;
          n.direction = 1;
          n.duration = T;
          n.flight_time = current.flight_time + T;
          n.g = current.g + T * (1.0 + params_.aerial_cost_per_s);
          push(std::move(n), parent, current_key);
        }
      }
    }
  }
  if (summary.status == SearchStatus::kSuccess || summary.status == SearchStatus::kNoPath) {
    summary.status = SearchStatus::kNoPath;
    summary.message = "open set exhausted: no path";
  }
  summary.expanded_nodes = expansions;
  summary.time_s = now_s_() - t0;
  return summary;
}

}  // namespace tabv::planner
