// Analytic signed distance of boxes and vertical cylinders.
#include "tabv/planner/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tabv::planner {
namespace {

// Signed distance of a 2-D "box" given the per-axis excesses e (e_k > 0: outside along axis k) and
// the outward unit directions n_k of each axis: the classic box SDF, with its gradient.
template <int N>
double ExcessDistance(const Eigen::Matrix<double, N, 1>& e, const Eigen::Matrix<double, 3, N>& n,
                      Eigen::Vector3d* grad) {
  const Eigen::Matrix<double, N, 1> pos = e.cwiseMax(0.0);
  const double outside = pos.norm();
  if (outside > 0.0) {
    if (grad != nullptr) *grad = n * pos / outside;
    return outside;
  }
  int k = 0;
  const double inside = e.maxCoeff(&k);  // <= 0: distance to the nearest face, negated
  if (grad != nullptr) *grad = n.col(k);
  return inside;
}

}  // namespace

double box_distance(const BoxObstacle& box, const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) {
  const Eigen::Vector3d center = 0.5 * (box.min_W + box.max_W);
  const Eigen::Vector3d half = 0.5 * (box.max_W - box.min_W);
  const Eigen::Vector3d d = p_W - center;
  const Eigen::Vector3d e = d.cwiseAbs() - half;
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) n(k, k) = d[k] >= 0.0 ? 1.0 : -1.0;
  return ExcessDistance<3>(e, n, grad_W);
}

double cylinder_distance(const CylinderObstacle& cyl, const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) {
  const Eigen::Vector2d d_xy = p_W.head<2>() - cyl.center_W;
  const double r = d_xy.norm();
  const double z_mid = 0.5 * (cyl.z_min_m + cyl.z_max_m);
  const double half_h = 0.5 * (cyl.z_max_m - cyl.z_min_m);
  const double dz = p_W.z() - z_mid;
  Eigen::Vector2d e(r - cyl.radius_m, std::abs(dz) - half_h);
  Eigen::Matrix<double, 3, 2> n = Eigen::Matrix<double, 3, 2>::Zero();
  if (r > 0.0) {
    n.col(0).head<2>() = d_xy / r;
  } else {
    n(0, 0) = 1.0;  // on the axis: any radial direction
  }
  n(2, 1) = dz >= 0.0 ? 1.0 : -1.0;
  return ExcessDistance<2>(e, n, grad_W);
}

PrimitiveField::PrimitiveField(const Eigen::AlignedBox3d& bounds, double max_distance_m)
    : bounds_(bounds), max_distance_m_(max_distance_m) {}

void PrimitiveField::add_box(const BoxObstacle& box) { boxes_.push_back(box); }
void PrimitiveField::add_cylinder(const CylinderObstacle& cylinder) { cylinders_.push_back(cylinder); }

double PrimitiveField::distance(const Eigen::Vector3d& p_W) const {
  double best = max_distance_m_;
  for (const BoxObstacle& b : boxes_) best = std::min(best, box_distance(b, p_W, nullptr));
  for (const CylinderObstacle& c : cylinders_) best = std::min(best, cylinder_distance(c, p_W, nullptr));
  return best;
}

double PrimitiveField::distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const {
  double best = max_distance_m_;
  grad_W->setZero();
  Eigen::Vector3d g;
  for (const BoxObstacle& b : boxes_) {
    const double d = box_distance(b, p_W, &g);
    if (d < best) {
      best = d;
      *grad_W = g;
    }
  }
  for (const CylinderObstacle& c : cylinders_) {
    const double d = cylinder_distance(c, p_W, &g);
    if (d < best) {
      best = d;
      *grad_W = g;
    }
  }
  return best;
}

}  // namespace tabv::planner
