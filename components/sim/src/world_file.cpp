#include "tabv/sim/world_file.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "tabv/config/config.hpp"
#include "tabv/sim/random.hpp"

namespace tabv::sim {
namespace {

constexpr std::uint64_t kForestStream = stream::kForest;  // random.hpp's table
/// The generator's bounds on work: pillars per forest, and distance checks between candidates and
/// the pillars near them (a dense forest that cannot be placed would otherwise take hours to give
/// up; shipped worlds need well under 10^6).
constexpr double kMaxPillars = 10000;
constexpr long kMaxSpacingChecks = 20'000'000;
/// Coordinates of world files (bounds, start, goal, obstacle centres), m: far enough for any map,
/// small enough that areas and extents stay finite and exact enough.
constexpr double kMaxCoordinate_m = 1e5;

bool valid_range(const Range& r) { return std::isfinite(r.min) && std::isfinite(r.max) && r.min <= r.max; }

std::string range_str(const Range& r) {
  std::ostringstream os;
  os << "[" << r.min << ", " << r.max << "]";
  return os.str();
}

// x positions of the fences: evenly spaced strictly between start and goal.
double fence_x(const ForestParams& p, const WorldInfo& info, int k) {
  const double sx = info.start_xy_m->x();
  const double gx = info.goal_xy_m->x();
  return sx + (k + 1) * (gx - sx) / (p.fence_count + 1);
}

}  // namespace

std::string validate(const ForestParams& p, const WorldInfo& info) {
  std::ostringstream e;
  if (!info.start_xy_m || !info.goal_xy_m)
    return info.start_xy_m ? "goal_xy_m: is required with forest" : "start_xy_m: is required with forest";
  if (!(p.pillar_density_per_m2 >= 0.0) || !std::isfinite(p.pillar_density_per_m2)) {
    return "pillar_density_per_m2: must be >= 0";
  }
  if (!valid_range(p.pillar_width_m) || p.pillar_width_m.min <= 0.0) {
    return "pillar_width_m: must be [min, max] with 0 < min <= max, got " + range_str(p.pillar_width_m);
  }
  if (!(p.cylinder_fraction >= 0.0 && p.cylinder_fraction <= 1.0)) {
    return "cylinder_fraction: must be in [0, 1]";
  }
  if (!(p.low_pillar_fraction >= 0.0 && p.low_pillar_fraction <= 1.0)) {
    return "low_pillar_fraction: must be in [0, 1]";
  }
  if (!valid_range(p.low_height_m) || p.low_height_m.min <= 0.0) {
    return "low_height_m: must be [min, max] with 0 < min <= max, got " + range_str(p.low_height_m);
  }
  if (p.low_height_m.max >= info.ceiling_m) {
    e << "low_height_m: max " << p.low_height_m.max << " must be below ceiling_m " << info.ceiling_m
      << " (low pillars must be flyable)";
    return e.str();
  }
  if (!valid_range(p.tall_height_m)) {
    return "tall_height_m: must be [min, max] with min <= max, got " + range_str(p.tall_height_m);
  }
  if (p.tall_height_m.min <= info.ceiling_m) {
    e << "tall_height_m: min " << p.tall_height_m.min << " must exceed ceiling_m " << info.ceiling_m
      << " (tall pillars must not be flyable)";
    return e.str();
  }
  if (p.fence_count < 0 || p.fence_count > 100) return "fence_count: must be in [0, 100]";
  if (p.fence_count > 0) {
    if (!(p.fence_height_m > 0.0) || p.fence_height_m >= info.ceiling_m) {
      e << "fence_height_m: must be in (0, ceiling_m = " << info.ceiling_m << ")";
      return e.str();
    }
    if (!(p.fence_thickness_m > 0.0) || !std::isfinite(p.fence_thickness_m)) {
      return "fence_thickness_m: must be > 0";
    }
  }
  if (!(p.clear_radius_m >= 0.0) || !std::isfinite(p.clear_radius_m)) return "clear_radius_m: must be >= 0";
  if (!(p.min_gap_m >= 0.0) || !std::isfinite(p.min_gap_m)) return "min_gap_m: must be >= 0";
  const Eigen::Vector2d& lo = info.bounds.min_xy_m;
  const Eigen::Vector2d& hi = info.bounds.max_xy_m;
  for (const Eigen::Vector2d* pt : {&*info.start_xy_m, &*info.goal_xy_m}) {
    if ((pt->array() < lo.array()).any() || (pt->array() > hi.array()).any()) {
      return pt == &*info.start_xy_m ? "start_xy_m: must lie inside bounds_m" : "goal_xy_m: must lie inside bounds_m";
    }
  }
  if (p.pillar_width_m.max * std::sqrt(2.0) >= (hi - lo).minCoeff()) {
    return "pillar_width_m: pillars do not fit in bounds_m";
  }
  if (!((hi - lo).allFinite() && p.pillar_density_per_m2 * (hi - lo).prod() <= kMaxPillars)) {
    e << "pillar_density_per_m2: " << p.pillar_density_per_m2 << " per m^2 on the " << (hi - lo).prod()
      << " m^2 of bounds_m is more than " << kMaxPillars << " pillars";
    return e.str();
  }
  for (int k = 0; k < p.fence_count; ++k) {
    const double x = fence_x(p, info, k);
    const double need = p.clear_radius_m + 0.5 * p.fence_thickness_m;
    if (std::abs(x - info.start_xy_m->x()) < need || std::abs(x - info.goal_xy_m->x()) < need) {
      e << "fence_count: fence " << k << " at x = " << x
        << " m enters the clear radius around start or goal (start and goal too close in x)";
      return e.str();
    }
  }
  return "";
}

World generate_forest(const WorldInfo& info, const ForestParams& p, std::optional<std::uint64_t> seed,
                      std::vector<Obstacle> obstacles, double grid_cell_m) {
  const std::string err = validate(p, info);
  if (!err.empty()) throw std::invalid_argument("forest: " + err);
  const Eigen::Vector2d& lo = info.bounds.min_xy_m;
  const Eigen::Vector2d& hi = info.bounds.max_xy_m;

  for (int k = 0; k < p.fence_count; ++k) {
    const Eigen::Vector2d c(fence_x(p, info, k), 0.5 * (lo.y() + hi.y()));
    obstacles.push_back(Obstacle::box(c, Eigen::Vector2d(p.fence_thickness_m, hi.y() - lo.y()), p.fence_height_m, 0.0,
                                      0.0, Obstacle::Kind::kFence));
  }

  Rng rng(seed.value_or(p.seed), kForestStream);
  const double area = (hi - lo).prod();
  const int n_pillars = static_cast<int>(std::lround(p.pillar_density_per_m2 * area));
  struct Circle {
    Eigen::Vector2d c;
    double r;
  };
  std::vector<Circle> placed;
  placed.reserve(static_cast<std::size_t>(n_pillars));
  // The placed pillars in square cells as wide as the largest spacing a pair can need (two widest
  // half-widths plus the gap): a candidate needs checking only against its cell's 3 x 3
  // neighbourhood, which decides as the check against every placed pillar did.
  const double cell_m = p.pillar_width_m.max + p.min_gap_m;
  auto cell_of = [&](const Eigen::Vector2d& c) {
    return std::pair<std::int64_t, std::int64_t>(static_cast<std::int64_t>(std::floor((c.x() - lo.x()) / cell_m)),
                                                 static_cast<std::int64_t>(std::floor((c.y() - lo.y()) / cell_m)));
  };
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<int>> cells;
  const long max_attempts = 200L * n_pillars + 1000;
  long attempts = 0;
  long checks = 0;
  while (static_cast<int>(placed.size()) < n_pillars) {
    if (++attempts > max_attempts || checks > kMaxSpacingChecks) {
      std::ostringstream os;
      os << "forest: placed only " << placed.size() << " of " << n_pillars << " pillars after " << attempts - 1
         << " attempts: lower pillar_density_per_m2 or min_gap_m";
      throw std::invalid_argument(os.str());
    }
    // Every attempt draws the same numbers in the same order, so the map depends on the seed only.
    const double width = rng.uniform(p.pillar_width_m.min, p.pillar_width_m.max);
    const bool cylinder = rng.uniform() < p.cylinder_fraction;
    const bool low = rng.uniform() < p.low_pillar_fraction;
    const double height = low ? rng.uniform(p.low_height_m.min, p.low_height_m.max)
                              : rng.uniform(p.tall_height_m.min, p.tall_height_m.max);
    const double yaw = rng.uniform(0.0, 1.5707963267948966) /* [0, pi/2) */;
    const double r = cylinder ? 0.5 * width : 0.5 * width * std::sqrt(2.0);
    const Eigen::Vector2d c(rng.uniform(lo.x() + r, hi.x() - r), rng.uniform(lo.y() + r, hi.y() - r));
    if ((c - *info.start_xy_m).norm() < p.clear_radius_m + r) continue;
    if ((c - *info.goal_xy_m).norm() < p.clear_radius_m + r) continue;
    // Spacing uses the half-width circle (a box's corners may come up to 0.21 w closer).
    const double r_gap = 0.5 * width;
    const auto [cx, cy] = cell_of(c);
    bool too_close = false;
    for (std::int64_t ix = cx - 1; ix <= cx + 1 && !too_close; ++ix) {
      for (std::int64_t iy = cy - 1; iy <= cy + 1 && !too_close; ++iy) {
        const auto it = cells.find({ix, iy});
        if (it == cells.end()) continue;
        for (int k : it->second) {
          ++checks;
          const Circle& q = placed[static_cast<std::size_t>(k)];
          if ((q.c - c).norm() < q.r + r_gap + p.min_gap_m) {
            too_close = true;
            break;
          }
        }
      }
    }
    if (too_close) continue;
    cells[{cx, cy}].push_back(static_cast<int>(placed.size()));
    placed.push_back({c, r_gap});
    const Obstacle::Kind kind = low ? Obstacle::Kind::kLowPillar : Obstacle::Kind::kTallPillar;
    obstacles.push_back(cylinder ? Obstacle::cylinder(c, 0.5 * width, height, 0.0, kind)
                                 : Obstacle::box(c, Eigen::Vector2d(width, width), height, yaw, 0.0, kind));
  }
  return World(info, std::move(obstacles), grid_cell_m);
}

// ---- file parsing --------------------------------------------------------------------------------

namespace {

// The world file's keys, read by the config loader; parse_root turns them into a WorldFile.
struct BoundsSpec {
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();
  template <class V>
  void visit(V& v) {
    v("min_xy", min_xy, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "lower corner (x, y)", config::kRequired});
    v("max_xy", max_xy, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "upper corner (x, y)", config::kRequired});
  }
  bool check_consistency(std::string* error) const {
    if ((max_xy - min_xy).minCoeff() > 0.0) return true;
    *error = "max_xy: must exceed bounds_m.min_xy in x and y";
    return false;
  }
};

struct BoxSpec {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_xy_m = Eigen::Vector2d::Zero();
  double height_m = 0.0;
  double yaw_rad = 0.0;
  double base_z_m = 0.0;
  template <class V>
  void visit(V& v) {
    v("center_xy_m", center_xy_m, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "centre (x, y)", config::kRequired});
    v("size_xy_m", size_xy_m, {"m", 1e-3, 1e4, "full size along its own x and y", config::kRequired});
    v("height_m", height_m, {"m", 1e-3, 1e4, "height above base_z_m", config::kRequired});
    v("yaw_rad", yaw_rad, {"rad", -100.0, 100.0, "rotation about z"});
    v("base_z_m", base_z_m, {"m", 0.0, 1e4, "bottom above the ground"});
  }
};

struct CylinderSpec {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  double height_m = 0.0;
  double base_z_m = 0.0;
  template <class V>
  void visit(V& v) {
    v("center_xy_m", center_xy_m, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "centre (x, y)", config::kRequired});
    v("radius_m", radius_m, {"m", 1e-3, 1e4, "radius", config::kRequired});
    v("height_m", height_m, {"m", 1e-3, 1e4, "height above base_z_m", config::kRequired});
    v("base_z_m", base_z_m, {"m", 0.0, 1e4, "bottom above the ground"});
  }
};

struct WorldFileSpec {
  std::string name;
  BoundsSpec bounds_m;
  double ceiling_m = WorldInfo{}.ceiling_m;
  std::optional<Eigen::Vector2d> start_xy_m;
  std::optional<Eigen::Vector2d> goal_xy_m;
  double grid_cell_m = 1.0;
  std::vector<BoxSpec> boxes;
  std::vector<CylinderSpec> cylinders;
  std::optional<ForestParams> forest;
  template <class V>
  void visit(V& v) {
    v("name", name, {"", {}, {}, "world name (default: the file stem)"});
    v("bounds_m", bounds_m, {"", {}, {}, "the map rectangle", config::kRequired});
    v("ceiling_m", ceiling_m, {"m", 1e-3, 1e4, "flight ceiling"});
    v("start_xy_m", start_xy_m, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "start (required with forest)"});
    v("goal_xy_m", goal_xy_m, {"m", -kMaxCoordinate_m, kMaxCoordinate_m, "goal (required with forest)"});
    v("grid_cell_m", grid_cell_m, {"m", 1e-3, 1e4, "cell of the obstacle query index"});
    v("boxes", boxes, {"", {}, {}, "box obstacles"});
    v("cylinders", cylinders, {"", {}, {}, "vertical cylinder obstacles"});
    v("forest", forest, {"", {}, {}, "seeded random forest added to the listed obstacles"});
  }
  WorldInfo info() const {
    WorldInfo i;
    i.name = name;
    i.bounds.min_xy_m = bounds_m.min_xy;
    i.bounds.max_xy_m = bounds_m.max_xy;
    i.ceiling_m = ceiling_m;
    i.start_xy_m = start_xy_m;
    i.goal_xy_m = goal_xy_m;
    return i;
  }
  bool check_consistency(std::string* error) const {
    if (!forest) return true;
    const std::string e = validate(*forest, info());
    if (e.empty()) return true;
    // validate() names forest fields, or start_xy_m / goal_xy_m at the top level.
    const bool top = e.rfind("start_xy_m", 0) == 0 || e.rfind("goal_xy_m", 0) == 0;
    *error = top ? e : "forest." + e;
    return false;
  }
};

std::string file_stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

WorldFile parse_root(const YAML::Node& root, const std::string& where) {
  const WorldFileSpec spec = config::load_node<WorldFileSpec>(root, config::Source(where));
  WorldFile f;
  f.path = where;
  f.info = spec.info();
  if (f.info.name.empty()) f.info.name = file_stem(where);
  f.grid_cell_m = spec.grid_cell_m;
  for (const BoxSpec& b : spec.boxes) {
    f.obstacles.push_back(Obstacle::box(b.center_xy_m, b.size_xy_m, b.height_m, b.yaw_rad, b.base_z_m));
  }
  for (const CylinderSpec& c : spec.cylinders) {
    f.obstacles.push_back(Obstacle::cylinder(c.center_xy_m, c.radius_m, c.height_m, c.base_z_m));
  }
  f.forest = spec.forest;
  return f;
}

}  // namespace

WorldFile parse_world_yaml(const std::string& yaml_text, const std::string& name_for_errors) {
  return parse_root(config::parse_text(yaml_text, name_for_errors), name_for_errors);
}

WorldFile parse_world_file(const std::string& path) { return parse_root(config::parse_file(path, "world file"), path); }

World build_world(const WorldFile& file, std::optional<std::uint64_t> seed_override) {
  try {
    if (file.forest) {
      return generate_forest(file.info, *file.forest, seed_override, file.obstacles, file.grid_cell_m);
    }
    return World(file.info, file.obstacles, file.grid_cell_m);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file.path + ": " + e.what());
  }
}

World load_world(const std::string& path, std::optional<std::uint64_t> seed_override) {
  return build_world(parse_world_file(path), seed_override);
}

}  // namespace tabv::sim
