#pragma once
/// @file
/// The distance field the planner plans against, and an analytic one for tests and benchmarks.
///
/// DistanceField is the planner's only view of the map: a signed Euclidean distance to the nearest
/// obstacle surface (positive outside, negative inside, metres, world frame W) with its gradient,
/// and the box the field covers. The ground plane the vehicle drives on is not an obstacle: the
/// planner keeps terrestrial motion at ground height and aerial motion above it by itself. The
/// mapping ESDF (tabv::mapping::Esdf) is adapted to this interface by a one-class adapter.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tabv::planner {

/// Signed distance field, metres, world frame.
///
/// Contract: the distance changes by at most the L1 distance between two points,
/// |d(p) - d(q)| <= |p - q|_1 (an exact Euclidean distance does, and so does the trilinear
/// interpolant of exact distances at voxel centres, whose partial derivatives are at most 1). The
/// search relies on it to skip the samples of a primitive that cannot reach an obstacle.
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  /// Signed distance to the nearest obstacle at p_W, m.
  virtual double distance(const Eigen::Vector3d& p_W) const = 0;
  /// Signed distance and its gradient (grad_W, not null) at p_W.
  virtual double distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const = 0;
  /// The region the field knows; planning outside it is refused. An empty box = no map.
  virtual Eigen::AlignedBox3d bounds() const = 0;
};

/// Axis-aligned box obstacle.
struct BoxObstacle {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
};

/// Vertical cylinder obstacle (a pillar) from z_min_m to z_max_m.
struct CylinderObstacle {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  double radius_m = 0.5;
  double z_min_m = 0.0;
  double z_max_m = 1.0;
};

/// Union of boxes and vertical cylinders with the analytic signed distance and gradient
/// (exact Euclidean distance for each primitive, minimum over primitives). Far from every obstacle
/// the distance is capped at max_distance_m with zero gradient, as a truncated ESDF is.
class PrimitiveField final : public DistanceField {
 public:
  explicit PrimitiveField(const Eigen::AlignedBox3d& bounds, double max_distance_m = 100.0);

  void add_box(const BoxObstacle& box);
  void add_cylinder(const CylinderObstacle& cylinder);
  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  const std::vector<CylinderObstacle>& cylinders() const { return cylinders_; }

  double distance(const Eigen::Vector3d& p_W) const override;
  double distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const override;
  Eigen::AlignedBox3d bounds() const override { return bounds_; }

 private:
  Eigen::AlignedBox3d bounds_;
  double max_distance_m_;
  std::vector<BoxObstacle> boxes_;
  std::vector<CylinderObstacle> cylinders_;
};

/// Any distance field sampled once on a regular grid over its bounds, then read by trilinear
/// interpolation (the gradient is the exact gradient of the interpolant), as an ESDF is read. Turns
/// the O(obstacles) PrimitiveField into an O(1) lookup for searches and benchmarks. Outside the
/// bounds the nearest grid value is used with zero gradient.
class SampledField final : public DistanceField {
 public:
  SampledField(const DistanceField& source, double resolution_m);

  double distance(const Eigen::Vector3d& p_W) const override;
  double distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const override;
  Eigen::AlignedBox3d bounds() const override { return bounds_; }
  double resolution_m() const { return resolution_m_; }

 private:
  double at(int ix, int iy, int iz) const { return values_[static_cast<std::size_t>((iz * ny_ + iy) * nx_ + ix)]; }
  Eigen::AlignedBox3d bounds_;
  double resolution_m_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> values_;
};

/// Signed distance (and gradient, if not null) of one box.
double box_distance(const BoxObstacle& box, const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W);
/// Signed distance (and gradient, if not null) of one capped vertical cylinder.
double cylinder_distance(const CylinderObstacle& cylinder, const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W);

}  // namespace tabv::planner
