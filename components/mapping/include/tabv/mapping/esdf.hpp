#pragma once
/// @file
/// Euclidean signed distance field over a bounded box of voxels, the map the planner's collision
/// cost queries (paper eq. 24). Eigen only: neither PCL nor OctoMap are included here.
///
/// Method: exact squared Euclidean distance transform, separable as in Felzenszwalb & Huttenlocher
/// (2012, "Distance Transforms of Sampled Functions"): a linear 1-D transform along z, the lower
/// envelope of parabolas along x (few sites are left after z), then along y, where nearly every
/// voxel is a site, a bounded search of the rows above and below, several voxels of a row at once
/// (SIMD), that stops at the distance found (exact: a farther voxel cannot give less). One field
/// holds both the distance of every non-obstacle voxel to the obstacles and the depth of every
/// obstacle voxel (distance to the nearest non-obstacle voxel): each voxel's nearest voxel of the
/// other set is computed, with the other set's voxels as zeros. Exact between voxel centres,
/// truncated at max_distance_m (which bounds the search).
///
/// Values (before smoothing, see EsdfOptions::smooth): with h the resolution, a voxel outside the obstacles holds
/// (distance of its centre to the nearest obstacle voxel centre) - h/2 and an obstacle voxel -(distance to the nearest
/// non-obstacle voxel centre - h/2): the zero level lies on the voxel faces between the two sets.
/// distance() interpolates the 8 voxel centres around p trilinearly; distance_and_gradient()
/// returns the exact gradient of that interpolant (continuous distance, piecewise-smooth gradient).
///
/// Unknown space (UnknownPolicy): kFree (default, optimistic as in Fast-Planner: the planner
/// plans through what it has not seen and replans as the map grows; unknown voxels are not
/// obstacles) or kOccupied (conservative: every unknown voxel is an obstacle). state() tells
/// unknown from free whatever the policy.
///
/// Outside the box: p is clamped to the box along each axis that it leaves; the value is that of
/// the clamped point and the gradient components along the clamped axes are 0. The planner keeps
/// its trajectory inside the box (the box is the planning window).
///
/// The ground plane is not an obstacle here (the vehicle drives on it; the mapping pipeline keeps
/// the floor out of the occupied set).
///
/// Local window: build() over a window (e.g. 20 x 20 x 4 m around the vehicle) reuses the buffers
/// when the size does not change, so that replanning never recomputes the whole 50 x 50 m map.
/// Obstacles outside the window are not seen; distances near the window's border are thus upper
/// bounds of the true ones.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tabv/mapping/occupancy_grid.hpp"

namespace tabv::sim {
class World;
}  // namespace tabv::sim

namespace tabv::mapping {

enum class UnknownPolicy { kFree, kOccupied };
const char* to_string(UnknownPolicy policy);

struct EsdfOptions {
  /// Distances saturate here (|value| <= max_distance_m, gradient 0 beyond). The collision cost
  /// only needs a margin; truncation makes the transform cheaper in open space.
  double max_distance_m = 4.0;
  UnknownPolicy unknown_policy = UnknownPolicy::kFree;
  /// Smooths the field with [1 2 1] / 4 along each axis after the transform. The filter keeps
  /// linear fields exact (a distance field is linear away from the surface and the medial
  /// surface), and it removes most of the voxel staircase that a binary occupancy grid puts into
  /// the gradient: on a rotated box or a cylinder at 0.1 m, the worst gradient direction error at
  /// 0.2-0.5 m from the surface drops from about 20-40 deg to a few degrees (esdf_test.cpp). Off:
  /// the exact voxel-centre transform.
  bool smooth = true;
  /// Threads for every pass (columns or planes are independent; the result does not depend on it).
  int threads = 1;
};

/// Timing and counts of one build (for status topics and the benchmark).
struct EsdfBuildSummary {
  double build_ms = 0.0;
  std::size_t voxels = 0;
  std::size_t obstacle_voxels = 0;
};

class Esdf {
 public:
  explicit Esdf(const EsdfOptions& options = {});

  /// Computes the field over the grid's box (at the grid's resolution). Every dimension must have
  /// at least 2 voxels and max_distance_m / resolution must be below 2048 (throws
  /// std::invalid_argument otherwise). Buffers are reused when the voxel count does not grow.
  EsdfBuildSummary build(const OccupancyGrid& grid);

  /// The ground-truth field of a known world over [min_W, max_W] (aligned outward to the
  /// resolution): every voxel centre holds the world's exact signed distance
  /// (sim::World::signed_distance: boxes and cylinders, ground excluded, clamped to
  /// +-max_distance_m); states from rasterise_world (every voxel known). Costs one analytic query
  /// per voxel: build it once per world, not per replan.
  static Esdf from_world(const sim::World& world, const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W,
                         double resolution_m, const EsdfOptions& options = {});

  /// Signed distance at p_W in metres, negative inside obstacles (see the file comment for the
  /// box border, unknown space and saturation). Requires a built field.
  double distance(const Eigen::Vector3d& p_W) const;
  /// Same, and *grad_W (if not null) = d distance / d p_W of the trilinear interpolant.
  double distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const;

  /// State of the voxel containing p_W (kUnknown outside the box).
  CellState state(const Eigen::Vector3d& p_W) const;
  /// Value stored at voxel (i, j, k) (its centre).
  float voxel_distance(int i, int j, int k) const { return dist_[index(i, j, k)]; }

  bool built() const { return !dist_.empty(); }
  /// The box [min_W, max_W] of whole voxels; values are defined at the voxel centres.
  const Eigen::Vector3d& min_W() const { return min_W_; }
  Eigen::Vector3d max_W() const { return min_W_ + size_.cast<double>() * resolution_m_; }
  bool contains(const Eigen::Vector3d& p_W) const;
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3i& size() const { return size_; }
  const EsdfOptions& options() const { return options_; }
  /// Bytes held (field, states, a plane aside, each thread's workspace of about three padded
  /// planes) - what a build of this size costs in memory: about 5 bytes per voxel.
  std::size_t memory_bytes() const;

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(size_.y()) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(size_.x()) +
           static_cast<std::size_t>(i);
  }

  // Per-thread workspace of build(), kept between builds.
  struct Scratch {
    std::vector<int> v;                   // first pass (lower envelope): sites, ...
    std::vector<std::int64_t> h, zn, zd;  // ... their offsets and interval ends
    std::vector<float> line;              // one row's result, then three rows of the x filter (y filter)
    std::vector<std::uint8_t> flags;      // the plane's obstacle flags (rows as in same / other)
    std::vector<float> same, other;       // second pass: the plane as seen from each kind, padded
  };

  EsdfOptions options_;
  Eigen::Vector3d min_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  double resolution_m_ = 0.1;
  std::vector<float> dist_;          // signed distance at voxel centres, m
  std::vector<CellState> states_;    // copy of the input states
  std::vector<float> plane_buffer_;  // z sweep and z smoothing: one plane aside
  std::vector<Scratch> scratch_;     // one per thread
};

}  // namespace tabv::mapping
