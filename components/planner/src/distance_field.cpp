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

SampledField::SampledField(const DistanceField& source, double resolution_m)
    : bounds_(source.bounds()), resolution_m_(resolution_m) {
  if (bounds_.isEmpty() || !(resolution_m > 0.0)) return;  // an empty field stays empty
  const Eigen::Vector3d size = bounds_.sizes();
  nx_ = static_cast<int>(std::ceil(size.x() / resolution_m)) + 1;
  ny_ = static_cast<int>(std::ceil(size.y() / resolution_m)) + 1;
  nz_ = static_cast<int>(std::ceil(size.z() / resolution_m)) + 1;
  values_.resize(static_cast<std::size_t>(nx_) * ny_ * nz_);
  for (int iz = 0; iz < nz_; ++iz) {
    for (int iy = 0; iy < ny_; ++iy) {
      for (int ix = 0; ix < nx_; ++ix) {
        const Eigen::Vector3d p = bounds_.min() + resolution_m * Eigen::Vector3d(ix, iy, iz);
        values_[static_cast<std::size_t>((iz * ny_ + iy) * nx_ + ix)] = static_cast<float>(source.distance(p));
      }
    }
  }
}

double SampledField::distance(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3d unused;
  return distance_and_gradient(p_W, &unused);
}

double SampledField::distance_and_gradient(const Eigen::Vector3d& p_W, Eigen::Vector3d* grad_W) const {
  grad_W->setZero();
  if (values_.empty()) return 0.0;
  const Eigen::Vector3d u = (p_W - bounds_.min()) / resolution_m_;
  const int n[3] = {nx_, ny_, nz_};
  int i0[3];
  double f[3];
  bool inside = true;
  for (int k = 0; k < 3; ++k) {
    const double c = std::clamp(u[k], 0.0, static_cast<double>(n[k] - 1));
    inside = inside && c == u[k];
    i0[k] = std::min(static_cast<int>(std::floor(c)), n[k] - 2 < 0 ? 0 : n[k] - 2);
    f[k] = c - i0[k];
  }
  const int x1 = std::min(i0[0] + 1, nx_ - 1), y1 = std::min(i0[1] + 1, ny_ - 1), z1 = std::min(i0[2] + 1, nz_ - 1);
  const double c000 = at(i0[0], i0[1], i0[2]), c100 = at(x1, i0[1], i0[2]);
  const double c010 = at(i0[0], y1, i0[2]), c110 = at(x1, y1, i0[2]);
  const double c001 = at(i0[0], i0[1], z1), c101 = at(x1, i0[1], z1);
  const double c011 = at(i0[0], y1, z1), c111 = at(x1, y1, z1);
  const double fx = f[0], fy = f[1], fz = f[2];
  const double c00 = c000 + fx * (c100 - c000), c10 = c010 + fx * (c110 - c010);
  const double c01 = c001 + fx * (c101 - c001), c11 = c011 + fx * (c111 - c011);
  const double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
  const double value = c0 + fz * (c1 - c0);
  if (inside) {
    const double dx = (1 - fy) * (1 - fz) * (c100 - c000) + fy * (1 - fz) * (c110 - c010) +
                      (1 - fy) * fz * (c101 - c001) + fy * fz * (c111 - c011);
    const double dy = (1 - fz) * (c10 - c00) + fz * (c11 - c01);
    const double dz = c1 - c0;
    *grad_W = Eigen::Vector3d(dx, dy, dz) / resolution_m_;
  }
  return value;
}

}  // namespace tabv::planner
