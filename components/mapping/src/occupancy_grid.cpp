#include "tabv/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tabv/sim/world.hpp"

namespace tabv::mapping {

const char* to_string(CellState state) {
  switch (state) {
    case CellState::kUnknown:
      return "unknown";
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
  }
  return "?";
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector3d& min_W, const Eigen::Vector3i& size, double resolution_m,
                             CellState fill) {
  reset(min_W, size, resolution_m, fill);
}

void OccupancyGrid::reset(const Eigen::Vector3d& min_W, const Eigen::Vector3i& size, double resolution_m,
                          CellState fill) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("OccupancyGrid: resolution_m must be > 0 (got " + std::to_string(resolution_m) + ")");
  }
  if ((size.array() <= 0).any()) {
    throw std::invalid_argument("OccupancyGrid: size must be positive in every axis (got " + std::to_string(size.x()) +
                                " x " + std::to_string(size.y()) + " x " + std::to_string(size.z()) + ")");
  }
  if (!min_W.allFinite()) throw std::invalid_argument("OccupancyGrid: min_W must be finite");
  min_W_ = min_W;
  size_ = size;
  resolution_m_ = resolution_m;
  cells_.assign(
      static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(size.z()),
      fill);
}

OccupancyGrid OccupancyGrid::aligned(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W, double resolution_m,
                                     CellState fill) {
  OccupancyGrid grid;
  grid.reset_aligned(min_W, max_W, resolution_m, fill);
  return grid;
}

void OccupancyGrid::reset_aligned(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W, double resolution_m,
                                  CellState fill) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("OccupancyGrid::aligned: resolution_m must be > 0");
  if (!min_W.allFinite() || !max_W.allFinite() || (max_W.array() <= min_W.array()).any()) {
    throw std::invalid_argument("OccupancyGrid::aligned: need finite min_W < max_W in every axis");
  }
  // A small epsilon so that a box edge already on the lattice is not pushed out by rounding.
  const Eigen::Vector3d lo = ((min_W / resolution_m).array() + 1e-9).floor() * resolution_m;
  const Eigen::Vector3d hi = ((max_W / resolution_m).array() - 1e-9).ceil() * resolution_m;
  const Eigen::Vector3i size = ((hi - lo) / resolution_m).array().round().cast<int>();
  reset(lo, size.cwiseMax(1), resolution_m, fill);
}

bool OccupancyGrid::voxel_of(const Eigen::Vector3d& p_W, Eigen::Vector3i* ijk) const {
  const Eigen::Vector3d u = (p_W - min_W_) / resolution_m_;
  if (!u.allFinite()) return false;
  const Eigen::Vector3i v = u.array().floor().cast<int>();
  if (!in_bounds(v.x(), v.y(), v.z())) return false;
  *ijk = v;
  return true;
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

std::size_t occupy_unknown_near_occupied(double radius_m, OccupancyGrid* grid) {
  if (!(radius_m > 0.0)) return 0;
  const double h = grid->resolution_m();
  // Offsets (in voxels) of the centres within radius_m: |offset| h <= radius_m (with a rounding
  // allowance, so that 0.3 m at 0.1 m reaches 3 voxels).
  const double r = radius_m + 1e-9;
  const int reach = static_cast<int>(std::floor(r / h));
  std::vector<Eigen::Vector3i> offsets;
  for (int dk = -reach; dk <= reach; ++dk) {
    for (int dj = -reach; dj <= reach; ++dj) {
      for (int di = -reach; di <= reach; ++di) {
        if ((di != 0 || dj != 0 || dk != 0) && h * std::sqrt(static_cast<double>(di * di + dj * dj + dk * dk)) <= r)
          offsets.emplace_back(di, dj, dk);
      }
    }
  }
  const Eigen::Vector3i n = grid->size();
  std::vector<Eigen::Vector3i> seeds;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        if (grid->at(i, j, k) == CellState::kOccupied) seeds.emplace_back(i, j, k);
      }
    }
  }
  std::size_t changed = 0;
  for (const Eigen::Vector3i& s : seeds) {
    for (const Eigen::Vector3i& o : offsets) {
      const Eigen::Vector3i v = s + o;
      if (!grid->in_bounds(v.x(), v.y(), v.z())) continue;
      CellState& c = grid->cells()[grid->index(v.x(), v.y(), v.z())];
      if (c == CellState::kUnknown) {
        c = CellState::kOccupied;
        ++changed;
      }
    }
  }
  return changed;
}

void rasterise_world(const sim::World& world, OccupancyGrid* grid) {
  std::fill(grid->cells().begin(), grid->cells().end(), CellState::kFree);
  const double h = grid->resolution_m();
  const Eigen::Vector3d lo = grid->min_W();
  const Eigen::Vector3i n = grid->size();
  for (const sim::Obstacle& o : world.obstacles()) {
    const Eigen::AlignedBox2d fp = o.footprint_aabb();
    // Voxels whose centre may lie in the obstacle's bounding box.
    const auto first = [&](double x, int axis) {
      return std::max(0, static_cast<int>(std::ceil((x - lo[axis]) / h - 0.5)));
    };
    const auto last = [&](double x, int axis) {
      return std::min(n[axis] - 1, static_cast<int>(std::floor((x - lo[axis]) / h - 0.5)));
    };
    const int i0 = first(fp.min().x(), 0), i1 = last(fp.max().x(), 0);
    const int j0 = first(fp.min().y(), 1), j1 = last(fp.max().y(), 1);
    const int k0 = first(o.base_z_m, 2), k1 = last(o.top_z_m(), 2);
    if (i0 > i1 || j0 > j1 || k0 > k1) continue;
    const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        // Prisms: the footprint test is the same for every z.
        const Eigen::Vector2d d = grid->center_W(i, j, 0).head<2>() - o.center_xy_m;
        bool inside = false;
        if (o.shape == sim::Obstacle::Shape::kCylinder) {
          inside = d.squaredNorm() <= o.radius_m * o.radius_m;
        } else {
          const double bx = c * d.x() + s * d.y();  // into the box axes
          const double by = -s * d.x() + c * d.y();
          inside = std::abs(bx) <= o.half_size_xy_m.x() && std::abs(by) <= o.half_size_xy_m.y();
        }
        if (!inside) continue;
        for (int k = k0; k <= k1; ++k) grid->set(i, j, k, CellState::kOccupied);
      }
    }
  }
}

}  // namespace tabv::mapping
