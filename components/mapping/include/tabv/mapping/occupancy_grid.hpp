#pragma once
/// @file
/// A dense box of voxels, each unknown, free or occupied: the input of the ESDF. It comes from the
/// OctoMap (OccupancyMap::rasterise) or, for the ground-truth path, straight from a world
/// (rasterise_world). Eigen only, so that the planner includes it cheaply.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tabv::sim {
class World;
}  // namespace tabv::sim

namespace tabv::mapping {

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
const char* to_string(CellState state);

/// Voxel (i, j, k) covers [min_W + (i, j, k) h, min_W + (i + 1, j + 1, k + 1) h), h = resolution;
/// its centre is min_W + (i + 0.5, j + 0.5, k + 0.5) h. Storage: x fastest, then y, then z.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Throws std::invalid_argument for a non-positive resolution or size.
  OccupancyGrid(const Eigen::Vector3d& min_W, const Eigen::Vector3i& size, double resolution_m,
                CellState fill = CellState::kUnknown);
  /// Same, reusing the storage when it is large enough.
  void reset(const Eigen::Vector3d& min_W, const Eigen::Vector3i& size, double resolution_m,
             CellState fill = CellState::kUnknown);

  /// The box [min_W, max_W] covered by whole voxels: min_W floored and max_W ceiled to multiples
  /// of resolution_m (so that voxels line up with an OctoMap of the same resolution).
  static OccupancyGrid aligned(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W, double resolution_m,
                               CellState fill = CellState::kUnknown);
  /// aligned() into this grid, reusing the storage when it is large enough.
  void reset_aligned(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W, double resolution_m,
                     CellState fill = CellState::kUnknown);

  const Eigen::Vector3d& min_W() const { return min_W_; }
  Eigen::Vector3d max_W() const { return min_W_ + size_.cast<double>() * resolution_m_; }
  const Eigen::Vector3i& size() const { return size_; }
  double resolution_m() const { return resolution_m_; }
  std::size_t cell_count() const { return cells_.size(); }

  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(size_.y()) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(size_.x()) +
           static_cast<std::size_t>(i);
  }
  bool in_bounds(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < size_.x() && j < size_.y() && k < size_.z();
  }
  CellState at(int i, int j, int k) const { return cells_[index(i, j, k)]; }
  void set(int i, int j, int k, CellState s) { cells_[index(i, j, k)] = s; }
  /// The voxel containing p_W; false if p_W is outside the box.
  bool voxel_of(const Eigen::Vector3d& p_W, Eigen::Vector3i* ijk) const;
  Eigen::Vector3d center_W(int i, int j, int k) const {
    return min_W_ + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
  }
  const std::vector<CellState>& cells() const { return cells_; }
  std::vector<CellState>& cells() { return cells_; }
  std::size_t count(CellState s) const;

 private:
  Eigen::Vector3d min_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  double resolution_m_ = 0.1;
  std::vector<CellState> cells_;
};

/// Unknown voxels whose centre lies within radius_m of an occupied voxel's centre become occupied;
/// free and occupied voxels keep their state, and only the voxels occupied on entry seed (no
/// chain). A depth camera sees a pillar's front face; its sides and back stay unknown, and a
/// planner that takes unknown space as free would otherwise cut around the unseen part. Returns
/// the number of voxels changed.
std::size_t occupy_unknown_near_occupied(double radius_m, OccupancyGrid* grid);

/// The known map of a world: every voxel whose centre lies inside an obstacle (box or cylinder)
/// is occupied, every other voxel free. The ground plane is not an obstacle (as in
/// World::signed_distance: the vehicle drives on it). grid keeps its geometry; its cells are
/// overwritten.
void rasterise_world(const sim::World& world, OccupancyGrid* grid);

}  // namespace tabv::mapping
