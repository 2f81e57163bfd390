#include "tabv/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tabv::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// Rotates a world xy offset into the box's own axes (rotation by -yaw); cs = (cos, sin) of the yaw.
Eigen::Vector2d to_box_axes(const Eigen::Vector2d& cs, const Eigen::Vector2d& d_xy) {
  return {cs.x() * d_xy.x() + cs.y() * d_xy.y(), -cs.y() * d_xy.x() + cs.x() * d_xy.y()};
}
Eigen::Vector2d yaw_cos_sin(const Obstacle& o) { return {std::cos(o.yaw_rad), std::sin(o.yaw_rad)}; }
Eigen::Vector2d to_box_axes(const Obstacle& o, const Eigen::Vector2d& d_xy) {
  return to_box_axes(yaw_cos_sin(o), d_xy);
}

Eigen::Vector2d from_box_axes(const Obstacle& o, const Eigen::Vector2d& d_local) {
  const double c = std::cos(o.yaw_rad);
  const double s = std::sin(o.yaw_rad);
  return {c * d_local.x() - s * d_local.y(), s * d_local.x() + c * d_local.y()};
}

// Signed distance of q (already relative to a centred, axis-aligned box of half extents h).
double box_sdf(const Eigen::Vector3d& q_rel, const Eigen::Vector3d& h, Eigen::Vector3d* grad) {
  const Eigen::Vector3d a = q_rel.cwiseAbs() - h;
  const Eigen::Vector3d outside = a.cwiseMax(0.0);
  const double out_len = outside.norm();
  int k = 0;
  const double inside = std::min(a.maxCoeff(&k), 0.0);
  if (grad != nullptr) {
    if (out_len > 0.0) {
      for (int i = 0; i < 3; ++i) {
        (*grad)[i] = (q_rel[i] >= 0.0 ? 1.0 : -1.0) * outside[i] / out_len;
      }
    } else {
      grad->setZero();
      (*grad)[k] = q_rel[k] >= 0.0 ? 1.0 : -1.0;
    }
  }
  return out_len + inside;
}

// Slab interval of origin + t * dir against [lo, hi] on one axis; false if empty.
bool slab(double origin, double dir, double lo, double hi, double* t_in, double* t_out) {
  if (dir == 0.0) {
    return origin >= lo && origin <= hi;  // parallel: all t or none
  }
  double t0 = (lo - origin) / dir;
  double t1 = (hi - origin) / dir;
  if (t0 > t1) std::swap(t0, t1);
  *t_in = std::max(*t_in, t0);
  *t_out = std::min(*t_out, t1);
  return *t_in <= *t_out;
}

}  // namespace

// ---- Obstacle ------------------------------------------------------------------------------------

Obstacle Obstacle::box(const Eigen::Vector2d& center_xy_m, const Eigen::Vector2d& size_xy_m, double height_m,
                       double yaw_rad, double base_z_m, Kind kind) {
  Obstacle o;
  o.shape = Shape::kBox;
  o.kind = kind;
  o.center_xy_m = center_xy_m;
  o.half_size_xy_m = 0.5 * size_xy_m;
  o.yaw_rad = yaw_rad;
  o.base_z_m = base_z_m;
  o.height_m = height_m;
  return o;
}

Obstacle Obstacle::cylinder(const Eigen::Vector2d& center_xy_m, double radius_m, double height_m, double base_z_m,
                            Kind kind) {
  Obstacle o;
  o.shape = Shape::kCylinder;
  o.kind = kind;
  o.center_xy_m = center_xy_m;
  o.radius_m = radius_m;
  o.base_z_m = base_z_m;
  o.height_m = height_m;
  return o;
}

double Obstacle::footprint_radius_m() const { return shape == Shape::kBox ? half_size_xy_m.norm() : radius_m; }

Eigen::AlignedBox2d Obstacle::footprint_aabb() const {
  Eigen::Vector2d half;
  if (shape == Shape::kBox) {
    const double c = std::abs(std::cos(yaw_rad));
    const double s = std::abs(std::sin(yaw_rad));
    half = {c * half_size_xy_m.x() + s * half_size_xy_m.y(), s * half_size_xy_m.x() + c * half_size_xy_m.y()};
  } else {
    half = {radius_m, radius_m};
  }
  return Eigen::AlignedBox2d(center_xy_m - half, center_xy_m + half);
}

std::string validate(const Obstacle& o) {
  std::ostringstream e;
  if (!finite2(o.center_xy_m)) e << "center_xy_m must be finite; ";
  if (!std::isfinite(o.base_z_m) || o.base_z_m < 0.0) e << "base_z_m must be >= 0; ";
  if (!std::isfinite(o.height_m) || o.height_m <= 0.0) e << "height_m must be > 0; ";
  if (o.shape == Obstacle::Shape::kBox) {
    if (!finite2(o.half_size_xy_m) || o.half_size_xy_m.minCoeff() <= 0.0) {
      e << "size_xy_m must be > 0 in x and y; ";
    }
    if (!std::isfinite(o.yaw_rad)) e << "yaw_rad must be finite; ";
  } else if (!std::isfinite(o.radius_m) || o.radius_m <= 0.0) {
    e << "radius_m must be > 0; ";
  }
  std::string s = e.str();
  if (!s.empty()) s.resize(s.size() - 2);
  return s;
}

const char* to_string(Obstacle::Shape shape) { return shape == Obstacle::Shape::kBox ? "box" : "cylinder"; }

const char* to_string(Obstacle::Kind kind) {
  switch (kind) {
    case Obstacle::Kind::kUser:
      return "user";
    case Obstacle::Kind::kLowPillar:
      return "low_pillar";
    case Obstacle::Kind::kTallPillar:
      return "tall_pillar";
    case Obstacle::Kind::kFence:
      return "fence";
  }
  return "?";
}

double obstacle_signed_distance(const Obstacle& o, const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient) {
  const double half_h = 0.5 * o.height_m;
  const double dz = p_W.z() - (o.base_z_m + half_h);
  const Eigen::Vector2d d_xy = p_W.head<2>() - o.center_xy_m;
  if (o.shape == Obstacle::Shape::kBox) {
    const Eigen::Vector2d l = to_box_axes(o, d_xy);
    Eigen::Vector3d g_local;
    const double sd =
        box_sdf(Eigen::Vector3d(l.x(), l.y(), dz), Eigen::Vector3d(o.half_size_xy_m.x(), o.half_size_xy_m.y(), half_h),
                gradient != nullptr ? &g_local : nullptr);
    if (gradient != nullptr) {
      gradient->head<2>() = from_box_axes(o, g_local.head<2>());
      gradient->z() = g_local.z();
    }
    return sd;
  }
  // Cylinder: a 2-D box in (radial distance, z).
  const double r = d_xy.norm();
  const Eigen::Vector2d a(r - o.radius_m, std::abs(dz) - half_h);
  const Eigen::Vector2d outside = a.cwiseMax(0.0);
  const double out_len = outside.norm();
  const double inside = std::min(std::max(a.x(), a.y()), 0.0);
  if (gradient != nullptr) {
    const Eigen::Vector2d radial = r > 0.0 ? Eigen::Vector2d(d_xy / r) : Eigen::Vector2d(1.0, 0.0);
    const double sz = dz >= 0.0 ? 1.0 : -1.0;
    Eigen::Vector2d g;  // (radial, z) components
    if (out_len > 0.0) {
      g = outside / out_len;
    } else {
      g = a.x() >= a.y() ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(0.0, 1.0);
    }
    gradient->head<2>() = g.x() * radial;
    gradient->z() = g.y() * sz;
  }
  return out_len + inside;
}

namespace {
// intersect_ray with the box's (cos, sin) of its yaw given (World keeps them: a ray cast tests
// many boxes, and sin and cos were a fifth of the depth camera's time).
bool intersect_ray_cs(const Obstacle& o, const Eigen::Vector2d& cs, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction, double t_max, double* t_hit) {
  double t_in = -kInf;
  double t_out = kInf;
  if (!slab(origin.z(), direction.z(), o.base_z_m, o.top_z_m(), &t_in, &t_out)) return false;
  const Eigen::Vector2d d_xy = origin.head<2>() - o.center_xy_m;
  if (o.shape == Obstacle::Shape::kBox) {
    const Eigen::Vector2d lo = to_box_axes(cs, d_xy);
    const Eigen::Vector2d ld = to_box_axes(cs, direction.head<2>());
    if (!slab(lo.x(), ld.x(), -o.half_size_xy_m.x(), o.half_size_xy_m.x(), &t_in, &t_out)) {
      return false;
    }
    if (!slab(lo.y(), ld.y(), -o.half_size_xy_m.y(), o.half_size_xy_m.y(), &t_in, &t_out)) {
      return false;
    }
  } else {
    // |d_xy + t * dir_xy|^2 = r^2
    const double a = direction.head<2>().squaredNorm();
    const double b = 2.0 * d_xy.dot(direction.head<2>());
    const double c = d_xy.squaredNorm() - o.radius_m * o.radius_m;
    if (a == 0.0) {
      if (c > 0.0) return false;
    } else {
      const double disc = b * b - 4.0 * a * c;
      if (disc < 0.0) return false;
      const double sq = std::sqrt(disc);
      // Numerically stable roots.
      const double qv = -0.5 * (b + (b >= 0.0 ? sq : -sq));
      double t0 = qv / a;
      double t1 = qv != 0.0 ? c / qv : t0;
      if (t0 > t1) std::swap(t0, t1);
      t_in = std::max(t_in, t0);
      t_out = std::min(t_out, t1);
      if (t_in > t_out) return false;
    }
  }
  if (t_out < 0.0) return false;
  const double t = std::max(t_in, 0.0);
  if (t > t_max) return false;
  *t_hit = t;
  return true;
}
}  // namespace

bool intersect_ray(const Obstacle& o, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                   double* t_hit) {
  return intersect_ray_cs(o, yaw_cos_sin(o), origin, direction, t_max, t_hit);
}

// ---- World ---------------------------------------------------------------------------------------

World::World() { build_grid(1.0); }

World::World(WorldInfo info, std::vector<Obstacle> obstacles, double grid_cell_m)
    : info_(std::move(info)), obstacles_(std::move(obstacles)) {
  if (!(grid_cell_m > 0.0) || !std::isfinite(grid_cell_m)) {
    throw std::invalid_argument("World '" + info_.name + "': grid_cell_m must be > 0");
  }
  if (!finite2(info_.bounds.min_xy_m) || !finite2(info_.bounds.max_xy_m) ||
      (info_.bounds.max_xy_m - info_.bounds.min_xy_m).minCoeff() <= 0.0) {
    throw std::invalid_argument("World '" + info_.name + "': bounds_m must have min < max in x and y");
  }
  if (!(info_.ceiling_m > 0.0) || !std::isfinite(info_.ceiling_m)) {
    throw std::invalid_argument("World '" + info_.name + "': ceiling_m must be > 0");
  }
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const std::string err = validate(obstacles_[i]);
    if (!err.empty()) {
      std::ostringstream os;
      os << "World '" << info_.name << "': obstacle " << i << " (" << to_string(obstacles_[i].shape) << "): " << err;
      throw std::invalid_argument(os.str());
    }
    max_top_z_m_ = std::max(max_top_z_m_, obstacles_[i].top_z_m());
    yaw_cs_.push_back(yaw_cos_sin(obstacles_[i]));
  }
  build_grid(grid_cell_m);
}

void World::build_grid(double cell_m) {
  Eigen::AlignedBox2d box(info_.bounds.min_xy_m, info_.bounds.max_xy_m);
  for (const Obstacle& o : obstacles_) box.extend(o.footprint_aabb());
  // Keep the index small for huge sparse worlds: at most ~4 M cells, and at most ~16 M entries
  // (obstacle x cell), so that many large obstacles cannot make it quadratic (an int overflow and
  // hours of filling before, found by fuzz/fuzz_world). The queries are exact at any cell size.
  const Eigen::Vector2d extent = box.sizes();
  while ((extent.x() / cell_m + 1.0) * (extent.y() / cell_m + 1.0) > 4.0e6) cell_m *= 2.0;
  auto entries = [&](double c) {
    double n = 0.0;
    for (const Obstacle& o : obstacles_) {
      const Eigen::Vector2d size = o.footprint_aabb().sizes();
      n += (std::min(size.x(), extent.x()) / c + 2.0) * (std::min(size.y(), extent.y()) / c + 2.0);
    }
    return n;
  };
  while (entries(cell_m) > 1.6e7 && cell_m < extent.maxCoeff()) cell_m *= 2.0;
  grid_.cell_m = cell_m;
  grid_.origin_xy_m = box.min();
  grid_.nx = std::max(1, static_cast<int>(std::ceil(extent.x() / cell_m)));
  grid_.ny = std::max(1, static_cast<int>(std::ceil(extent.y() / cell_m)));
  const int n_cells = grid_.nx * grid_.ny;

  auto cell_range = [&](const Obstacle& o, int* x0, int* x1, int* y0, int* y1) {
    const Eigen::AlignedBox2d fp = o.footprint_aabb();
    *x0 = std::clamp(static_cast<int>(std::floor((fp.min().x() - grid_.origin_xy_m.x()) / cell_m)), 0, grid_.nx - 1);
    *x1 = std::clamp(static_cast<int>(std::floor((fp.max().x() - grid_.origin_xy_m.x()) / cell_m)), 0, grid_.nx - 1);
    *y0 = std::clamp(static_cast<int>(std::floor((fp.min().y() - grid_.origin_xy_m.y()) / cell_m)), 0, grid_.ny - 1);
    *y1 = std::clamp(static_cast<int>(std::floor((fp.max().y() - grid_.origin_xy_m.y()) / cell_m)), 0, grid_.ny - 1);
  };
  std::vector<int> counts(static_cast<std::size_t>(n_cells) + 1, 0);
  for (const Obstacle& o : obstacles_) {
    int x0, x1, y0, y1;
    cell_range(o, &x0, &x1, &y0, &y1);
    for (int ix = x0; ix <= x1; ++ix) {
      for (int iy = y0; iy <= y1; ++iy) ++counts[static_cast<std::size_t>(iy * grid_.nx + ix) + 1];
    }
  }
  grid_.offsets.assign(counts.size(), 0);
  for (std::size_t c = 1; c < counts.size(); ++c) grid_.offsets[c] = grid_.offsets[c - 1] + counts[c];
  grid_.items.assign(static_cast<std::size_t>(grid_.offsets.back()), 0);
  grid_.top_z_m.assign(static_cast<std::size_t>(n_cells), -kInf);
  std::vector<int> fill(grid_.offsets.begin(), grid_.offsets.end() - 1);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    int x0, x1, y0, y1;
    cell_range(obstacles_[i], &x0, &x1, &y0, &y1);
    for (int ix = x0; ix <= x1; ++ix) {
      for (int iy = y0; iy <= y1; ++iy) {
        const std::size_t c = static_cast<std::size_t>(iy * grid_.nx + ix);
        grid_.items[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(i);
        grid_.top_z_m[c] = std::max(grid_.top_z_m[c], obstacles_[i].top_z_m());
      }
    }
  }
}

double World::nearest_in_square(const Eigen::Vector3d& p_W, double half_m, int* best_index) const {
  const double c = grid_.cell_m;
  const int x0 =
      std::clamp(static_cast<int>(std::floor((p_W.x() - half_m - grid_.origin_xy_m.x()) / c)), 0, grid_.nx - 1);
  const int x1 =
      std::clamp(static_cast<int>(std::floor((p_W.x() + half_m - grid_.origin_xy_m.x()) / c)), 0, grid_.nx - 1);
  const int y0 =
      std::clamp(static_cast<int>(std::floor((p_W.y() - half_m - grid_.origin_xy_m.y()) / c)), 0, grid_.ny - 1);
  const int y1 =
      std::clamp(static_cast<int>(std::floor((p_W.y() + half_m - grid_.origin_xy_m.y()) / c)), 0, grid_.ny - 1);
  double best = kInf;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t cell = static_cast<std::size_t>(iy * grid_.nx + ix);
      for (int k = grid_.offsets[cell]; k < grid_.offsets[cell + 1]; ++k) {
        const int i = grid_.items[static_cast<std::size_t>(k)];
        const double d = obstacle_signed_distance(obstacles_[static_cast<std::size_t>(i)], p_W);
        if (d < best || (d == best && i < *best_index)) {
          best = d;
          *best_index = i;
        }
      }
    }
  }
  return best;
}

double World::signed_distance(const Eigen::Vector3d& p_W, Eigen::Vector3d* gradient) const {
  if (obstacles_.empty()) {
    if (gradient != nullptr) gradient->setZero();
    return kInf;
  }
  // Any obstacle outside the square of half-width h about p has an xy distance > h, hence a 3-D
  // distance > h; so the best distance found inside the square is exact once it is <= h.
  const Eigen::Vector2d far =
      (p_W.head<2>() - grid_.origin_xy_m)
          .cwiseAbs()
          .cwiseMax(
              (p_W.head<2>() - grid_.origin_xy_m - grid_.cell_m * Eigen::Vector2d(grid_.nx, grid_.ny)).cwiseAbs());
  const double h_all = far.maxCoeff() + grid_.cell_m;  // square that covers the whole grid
  double h = grid_.cell_m;
  int best_index = static_cast<int>(obstacles_.size());
  double best = kInf;
  while (true) {
    best_index = static_cast<int>(obstacles_.size());
    best = nearest_in_square(p_W, h, &best_index);
    if (best <= h || h >= h_all) break;
    // A candidate at distance best exists, so a square of half-width best is enough.
    h = std::min(std::isfinite(best) ? best : 2.0 * h, h_all);
  }
  if (gradient != nullptr) {
    obstacle_signed_distance(obstacles_[static_cast<std::size_t>(best_index)], p_W, gradient);
  }
  return best;
}

bool World::is_occupied(const Eigen::Vector3d& p_W, double inflation_m) const {
  if (p_W.z() < 0.0) return true;
  if (obstacles_.empty()) return false;
  int best_index = 0;
  const double d = nearest_in_square(p_W, std::max(inflation_m, 0.0), &best_index);
  return d <= inflation_m;
}

void World::obstacles_near(const Eigen::Vector2d& center_xy_m, double radius_m, std::vector<int>* out) const {
  const std::size_t first = out->size();
  const double c = grid_.cell_m;
  const int x0 = std::clamp(static_cast<int>(std::floor((center_xy_m.x() - radius_m - grid_.origin_xy_m.x()) / c)), 0,
                            grid_.nx - 1);
  const int x1 = std::clamp(static_cast<int>(std::floor((center_xy_m.x() + radius_m - grid_.origin_xy_m.x()) / c)), 0,
                            grid_.nx - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((center_xy_m.y() - radius_m - grid_.origin_xy_m.y()) / c)), 0,
                            grid_.ny - 1);
  const int y1 = std::clamp(static_cast<int>(std::floor((center_xy_m.y() + radius_m - grid_.origin_xy_m.y()) / c)), 0,
                            grid_.ny - 1);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t cell = static_cast<std::size_t>(iy * grid_.nx + ix);
      for (int k = grid_.offsets[cell]; k < grid_.offsets[cell + 1]; ++k) {
        const int i = grid_.items[static_cast<std::size_t>(k)];
        const Obstacle& o = obstacles_[static_cast<std::size_t>(i)];
        // Exact xy distance from the centre to the footprint (a flat version of the SDF).
        Eigen::Vector3d p(center_xy_m.x(), center_xy_m.y(), o.base_z_m + 0.5 * o.height_m);
        if (obstacle_signed_distance(o, p) <= radius_m) out->push_back(i);
      }
    }
  }
  std::sort(out->begin() + static_cast<std::ptrdiff_t>(first), out->end());
  out->erase(std::unique(out->begin() + static_cast<std::ptrdiff_t>(first), out->end()), out->end());
}

RayHit World::cast_ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m,
                       bool include_ground) const {
  RayHit result;
  double t_end = max_range_m;
  if (include_ground) {
    if (o.z() < 0.0) {
      result = {true, 0.0, RayHit::kGround};
      return result;
    }
    if (d.z() < 0.0) {
      const double t_ground = -o.z() / d.z();
      if (t_ground <= t_end) {
        t_end = t_ground;
        result = {true, t_ground, RayHit::kGround};
      }
    }
  }
  if (obstacles_.empty()) return result;

  // Clip the ray to the grid rectangle in xy.
  const double c = grid_.cell_m;
  const Eigen::Vector2d gmin = grid_.origin_xy_m;
  const Eigen::Vector2d gmax = gmin + c * Eigen::Vector2d(grid_.nx, grid_.ny);
  double ta = 0.0;
  double tb = t_end;
  if (!slab(o.x(), d.x(), gmin.x(), gmax.x(), &ta, &tb)) return result;
  if (!slab(o.y(), d.y(), gmin.y(), gmax.y(), &ta, &tb)) return result;
  // Nothing above the tallest obstacle can be hit.
  if (d.z() >= 0.0 && o.z() > max_top_z_m_) return result;
  if (d.z() > 0.0) tb = std::min(tb, (max_top_z_m_ - o.z()) / d.z());
  if (ta > tb) return result;

  // 2-D DDA over the cells the ray crosses (Amanatides & Woo).
  const Eigen::Vector3d p0 = o + ta * d;
  int ix = std::clamp(static_cast<int>(std::floor((p0.x() - gmin.x()) / c)), 0, grid_.nx - 1);
  int iy = std::clamp(static_cast<int>(std::floor((p0.y() - gmin.y()) / c)), 0, grid_.ny - 1);
  const int step_x = d.x() > 0.0 ? 1 : -1;
  const int step_y = d.y() > 0.0 ? 1 : -1;
  const double dt_x = d.x() != 0.0 ? c / std::abs(d.x()) : kInf;
  const double dt_y = d.y() != 0.0 ? c / std::abs(d.y()) : kInf;
  double t_next_x = d.x() != 0.0 ? ((gmin.x() + (ix + (step_x > 0 ? 1 : 0)) * c) - o.x()) / d.x() : kInf;
  double t_next_y = d.y() != 0.0 ? ((gmin.y() + (iy + (step_y > 0 ? 1 : 0)) * c) - o.y()) / d.y() : kInf;
  double best_t = t_end;
  int best_i = RayHit::kNone;
  double t_cell_in = ta;
  while (true) {
    const double t_cell_out = std::min({t_next_x, t_next_y, tb});
    const std::size_t cell = static_cast<std::size_t>(iy * grid_.nx + ix);
    // Skip the cell if the ray passes above everything in it.
    const double z_low = o.z() + d.z() * (d.z() >= 0.0 ? t_cell_in : t_cell_out);
    if (z_low <= grid_.top_z_m[cell]) {
      for (int k = grid_.offsets[cell]; k < grid_.offsets[cell + 1]; ++k) {
        const int i = grid_.items[static_cast<std::size_t>(k)];
        double t = 0.0;
        const auto oi = static_cast<std::size_t>(i);
        if (intersect_ray_cs(obstacles_[oi], yaw_cs_[oi], o, d, best_t, &t) &&
            (best_i == RayHit::kNone || t < best_t || (t == best_t && i < best_i))) {
          best_t = t;
          best_i = i;
        }
      }
    }
    if (best_i != RayHit::kNone && best_t <= t_cell_out) break;
    if (t_cell_out >= tb) break;
    if (t_next_x < t_next_y) {
      ix += step_x;
      t_cell_in = t_next_x;
      t_next_x += dt_x;
    } else {
      iy += step_y;
      t_cell_in = t_next_y;
      t_next_y += dt_y;
    }
    if (ix < 0 || iy < 0 || ix >= grid_.nx || iy >= grid_.ny) break;
  }
  if (best_i != RayHit::kNone) {
    result = {true, best_t, best_i};
  }
  return result;
}

}  // namespace tabv::sim
