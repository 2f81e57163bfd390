#include "tabv/sim/world_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tabv/sim/random.hpp"
#include "yaml_util.hpp"

namespace tabv::sim {
namespace {

constexpr std::uint64_t kForestStream = 101;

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
  if (!info.start_xy_m || !info.goal_xy_m) return "start_xy_m and goal_xy_m are required by forest";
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
  const long max_attempts = 200L * n_pillars + 1000;
  long attempts = 0;
  while (static_cast<int>(placed.size()) < n_pillars) {
    if (++attempts > max_attempts) {
      std::ostringstream os;
      os << "forest: placed only " << placed.size() << " of " << n_pillars << " pillars after " << max_attempts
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
    bool too_close = false;
    for (const Circle& q : placed) {
      if ((q.c - c).norm() < q.r + r_gap + p.min_gap_m) {
        too_close = true;
        break;
      }
    }
    if (too_close) continue;
    placed.push_back({c, r_gap});
    const Obstacle::Kind kind = low ? Obstacle::Kind::kLowPillar : Obstacle::Kind::kTallPillar;
    obstacles.push_back(cylinder ? Obstacle::cylinder(c, 0.5 * width, height, 0.0, kind)
                                 : Obstacle::box(c, Eigen::Vector2d(width, width), height, yaw, 0.0, kind));
  }
  return World(info, std::move(obstacles), grid_cell_m);
}

// ---- file parsing --------------------------------------------------------------------------------

namespace {

Range read_range(const detail::YamlContext& ctx, const YAML::Node& n, const std::string& key) {
  const Eigen::Vector2d v = ctx.as_vector<2>(n, key);
  if (v.x() > v.y()) ctx.fail(n, key, "min must not exceed max");
  return {v.x(), v.y()};
}

void positive(const detail::YamlContext& ctx, const YAML::Node& n, const std::string& key, double v) {
  if (!(v > 0.0)) ctx.fail(n, key, "must be > 0");
}

Obstacle read_obstacle(const detail::YamlContext& ctx, const YAML::Node& n, const std::string& key,
                       Obstacle::Shape shape) {
  Obstacle o;
  o.shape = shape;
  if (shape == Obstacle::Shape::kBox) {
    ctx.check_keys(n, key, {"center_xy_m", "size_xy_m", "height_m", "yaw_rad", "base_z_m"});
  } else {
    ctx.check_keys(n, key, {"center_xy_m", "radius_m", "height_m", "base_z_m"});
  }
  auto required = [&](const char* k) {
    if (!n[k]) ctx.fail(n, detail::YamlContext::join(key, k), "is required");
    return n[k];
  };
  o.center_xy_m = ctx.as_vector<2>(required("center_xy_m"), key + ".center_xy_m");
  o.height_m = ctx.as_double(required("height_m"), key + ".height_m");
  positive(ctx, n["height_m"], key + ".height_m", o.height_m);
  if (n["base_z_m"]) {
    o.base_z_m = ctx.as_double(n["base_z_m"], key + ".base_z_m");
    if (o.base_z_m < 0.0) ctx.fail(n["base_z_m"], key + ".base_z_m", "must be >= 0 (above the ground)");
  }
  if (shape == Obstacle::Shape::kBox) {
    const Eigen::Vector2d size = ctx.as_vector<2>(required("size_xy_m"), key + ".size_xy_m");
    if (size.minCoeff() <= 0.0) ctx.fail(n["size_xy_m"], key + ".size_xy_m", "must be > 0 in x and y");
    o.half_size_xy_m = 0.5 * size;
    if (n["yaw_rad"]) o.yaw_rad = ctx.as_double(n["yaw_rad"], key + ".yaw_rad");
  } else {
    o.radius_m = ctx.as_double(required("radius_m"), key + ".radius_m");
    positive(ctx, n["radius_m"], key + ".radius_m", o.radius_m);
  }
  return o;
}

ForestParams read_forest(const detail::YamlContext& ctx, const YAML::Node& n) {
  const std::string k = "forest";
  ctx.check_keys(
      n, k,
      {"seed", "pillar_density_per_m2", "pillar_width_m", "cylinder_fraction", "low_pillar_fraction", "low_height_m",
       "tall_height_m", "fence_count", "fence_height_m", "fence_thickness_m", "clear_radius_m", "min_gap_m"});
  ForestParams p;
  auto key = [&](const char* name) { return k + "." + name; };
  if (n["seed"]) p.seed = ctx.as_uint64(n["seed"], key("seed"));
  if (n["pillar_density_per_m2"])
    p.pillar_density_per_m2 = ctx.as_double(n["pillar_density_per_m2"], key("pillar_density_per_m2"));
  if (n["pillar_width_m"]) p.pillar_width_m = read_range(ctx, n["pillar_width_m"], key("pillar_width_m"));
  if (n["cylinder_fraction"]) p.cylinder_fraction = ctx.as_double(n["cylinder_fraction"], key("cylinder_fraction"));
  if (n["low_pillar_fraction"])
    p.low_pillar_fraction = ctx.as_double(n["low_pillar_fraction"], key("low_pillar_fraction"));
  if (n["low_height_m"]) p.low_height_m = read_range(ctx, n["low_height_m"], key("low_height_m"));
  if (n["tall_height_m"]) p.tall_height_m = read_range(ctx, n["tall_height_m"], key("tall_height_m"));
  if (n["fence_count"]) {
    const long long c = ctx.as_int(n["fence_count"], key("fence_count"));
    if (c < 0 || c > 100) ctx.fail(n["fence_count"], key("fence_count"), "must be in [0, 100]");
    p.fence_count = static_cast<int>(c);
  }
  if (n["fence_height_m"]) p.fence_height_m = ctx.as_double(n["fence_height_m"], key("fence_height_m"));
  if (n["fence_thickness_m"]) p.fence_thickness_m = ctx.as_double(n["fence_thickness_m"], key("fence_thickness_m"));
  if (n["clear_radius_m"]) p.clear_radius_m = ctx.as_double(n["clear_radius_m"], key("clear_radius_m"));
  if (n["min_gap_m"]) p.min_gap_m = ctx.as_double(n["min_gap_m"], key("min_gap_m"));
  return p;
}

std::string file_stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

WorldFile parse_root(const YAML::Node& root, const std::string& where) {
  const detail::YamlContext ctx(where);
  ctx.check_keys(
      root, "",
      {"name", "bounds_m", "ceiling_m", "start_xy_m", "goal_xy_m", "grid_cell_m", "boxes", "cylinders", "forest"});
  WorldFile f;
  f.path = where;
  f.info.name = root["name"] ? ctx.as_string(root["name"], "name") : file_stem(where);
  if (!root["bounds_m"]) ctx.fail(root, "bounds_m", "is required");
  {
    const YAML::Node b = root["bounds_m"];
    ctx.check_keys(b, "bounds_m", {"min_xy", "max_xy"});
    if (!b["min_xy"]) ctx.fail(b, "bounds_m.min_xy", "is required");
    if (!b["max_xy"]) ctx.fail(b, "bounds_m.max_xy", "is required");
    f.info.bounds.min_xy_m = ctx.as_vector<2>(b["min_xy"], "bounds_m.min_xy");
    f.info.bounds.max_xy_m = ctx.as_vector<2>(b["max_xy"], "bounds_m.max_xy");
    if ((f.info.bounds.max_xy_m - f.info.bounds.min_xy_m).minCoeff() <= 0.0) {
      ctx.fail(b["max_xy"], "bounds_m.max_xy", "must exceed bounds_m.min_xy in x and y");
    }
  }
  if (root["ceiling_m"]) {
    f.info.ceiling_m = ctx.as_double(root["ceiling_m"], "ceiling_m");
    positive(ctx, root["ceiling_m"], "ceiling_m", f.info.ceiling_m);
  }
  if (root["start_xy_m"]) f.info.start_xy_m = ctx.as_vector<2>(root["start_xy_m"], "start_xy_m");
  if (root["goal_xy_m"]) f.info.goal_xy_m = ctx.as_vector<2>(root["goal_xy_m"], "goal_xy_m");
  if (root["grid_cell_m"]) {
    f.grid_cell_m = ctx.as_double(root["grid_cell_m"], "grid_cell_m");
    positive(ctx, root["grid_cell_m"], "grid_cell_m", f.grid_cell_m);
  }
  for (const auto& [key, shape] :
       {std::make_pair("boxes", Obstacle::Shape::kBox), std::make_pair("cylinders", Obstacle::Shape::kCylinder)}) {
    const YAML::Node list = root[key];
    if (!list) continue;
    if (!list.IsSequence()) ctx.fail(list, key, "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      f.obstacles.push_back(read_obstacle(ctx, list[i], std::string(key) + "[" + std::to_string(i) + "]", shape));
    }
  }
  if (root["forest"]) {
    const YAML::Node n = root["forest"];
    f.forest = read_forest(ctx, n);
    const std::string err = validate(*f.forest, f.info);
    if (!err.empty()) {
      // Messages start with the field name; point at that key's line when it is in the file.
      const std::string field = err.substr(0, err.find(':'));
      if (n[field]) ctx.fail(n[field], "forest." + field, err.substr(err.find(':') + 2));
      ctx.fail(n, "forest", err);
    }
  }
  return f;
}

}  // namespace

WorldFile parse_world_yaml(const std::string& yaml_text, const std::string& name_for_errors) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(name_for_errors + ": YAML syntax error: " + e.what());
  }
  return parse_root(root, name_for_errors);
}

WorldFile parse_world_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world_yaml(ss.str(), path);
}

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
