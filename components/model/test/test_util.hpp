#pragma once
// Helpers shared by the model tests: random states and central finite differences.

#include <cmath>
#include <functional>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tabv/model/dynamics.hpp"

namespace tabv::model::test {

inline Eigen::Vector4d RandomUnitQuaternion(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector4d q(n(*rng), n(*rng), n(*rng), n(*rng));
  return q.normalized();
}

inline Eigen::Vector4d QuatFromZyx(double yaw, double pitch, double roll) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

inline Eigen::Matrix3d RotationOf(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Angle of the rotation between two attitudes (sign-independent), rad; atan2 form, accurate near 0.
inline double AttitudeError(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
  const Eigen::Quaterniond d = qa.normalized().conjugate() * qb.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

// Five-point central finite-difference Jacobian of f: R^n -> R^m at x (truncation error O(h^4)).
template <int M, int N>
Eigen::Matrix<double, M, N> NumericJacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const Eigen::Matrix<double, N, 1>&)>& f,
    const Eigen::Matrix<double, N, 1>& x, double h = 1e-4) {
  Eigen::Matrix<double, M, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> x1 = x, x2 = x, x3 = x, x4 = x;
    x1[i] += 2.0 * h;
    x2[i] += h;
    x3[i] -= h;
    x4[i] -= 2.0 * h;
    J.col(i) = (-f(x1) + 8.0 * f(x2) - 8.0 * f(x3) + f(x4)) / (12.0 * h);
  }
  return J;
}

// max |A - B| / max(1, max |B|): relative to the Jacobian's scale, with an absolute floor of 1.
template <typename A, typename B>
double RelativeError(const A& analytic, const B& numeric) {
  return (analytic - numeric).cwiseAbs().maxCoeff() / std::max(1.0, numeric.cwiseAbs().maxCoeff());
}

}  // namespace tabv::model::test
