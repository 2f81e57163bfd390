// Rotor allocation, paper eq. 3, with the saturation policy documented in allocation.hpp.
#include "tabv/model/allocation.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace tabv::model {

Allocation::Allocation(const VehicleParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument("Allocation: invalid VehicleParams: " + error);
  const double kappa = params.torque_to_thrust_ratio_m();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = params.rotor_position_B(i);
    // Thrust t_i along z_B at r gives torque r x (0, 0, t_i) = (y_i t_i, -x_i t_i, 0) plus the reaction
    // torque sign_i kappa t_i about z_B. This reproduces the columns of eq. 3.
    M_(0, i) = 1.0;
    M_(1, i) = r.y();
    M_(2, i) = -r.x();
    M_(3, i) = VehicleParams::rotor_yaw_sign(i) * kappa;
  }
  M_inv_ = M_.inverse();
  t_min_ = params.rotor_thrust_min_N;
  t_max_ = params.rotor_thrust_max_N;
}

namespace {

// Largest a in [0, 1] with t + a y inside [lo, hi] for every rotor, or -1 if there is none.
double MaxAlpha(const Eigen::Vector4d& t, const Eigen::Vector4d& y, double lo, double hi) {
  double a_min = 0.0, a_max = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (y[i] > 0.0) {
      a_min = std::max(a_min, (lo - t[i]) / y[i]);
      a_max = std::min(a_max, (hi - t[i]) / y[i]);
    } else if (y[i] < 0.0) {
      a_min = std::max(a_min, (hi - t[i]) / y[i]);
      a_max = std::min(a_max, (lo - t[i]) / y[i]);
    } else if (t[i] < lo || t[i] > hi) {
      return -1.0;
    }
  }
  return a_min <= a_max ? a_max : -1.0;
}

// Smallest-magnitude common shift d with t + d inside [lo, hi] (t's spread must fit).
double MinShift(const Eigen::Vector4d& t, double lo, double hi) {
  const double need_up = lo - t.minCoeff();    // d >= need_up
  const double room_down = hi - t.maxCoeff();  // d <= room_down
  if (need_up > 0.0) return need_up;
  if (room_down < 0.0) return room_down;
  return 0.0;
}

}  // namespace

Eigen::Vector4d Allocation::thrusts_from_wrench(const Eigen::Vector4d& wrench, AllocationResult* out) const {
  AllocationResult& r = *out;
  r = AllocationResult();
  const double range = t_max_ - t_min_;

  // 0. A feasible demand is returned exactly.
  const Eigen::Vector4d t_full = M_inv_ * wrench;
  if (t_full.minCoeff() >= t_min_ && t_full.maxCoeff() <= t_max_) {
    r.thrusts_N = t_full;
    r.achieved_wrench = wrench;
    return r.thrusts_N;
  }
  r.saturated = true;

  // 1. Roll/pitch part, scaled down if its spread alone exceeds the rotor range.
  Eigen::Vector4d t_tau = M_inv_.col(1) * wrench[1] + M_inv_.col(2) * wrench[2];
  const double spread = t_tau.maxCoeff() - t_tau.minCoeff();
  if (spread > range) {
    r.roll_pitch_scale = range / spread;
    t_tau *= r.roll_pitch_scale;
  }
  const Eigen::Vector4d t_base = M_inv_.col(0) * wrench[0] + t_tau;
  const Eigen::Vector4d t_yaw = M_inv_.col(3) * wrench[3];

  // 2. Keep T and the roll/pitch torque if some yaw scale in [0, 1] fits; take the largest.
  double alpha = r.roll_pitch_scale < 1.0 ? -1.0 : MaxAlpha(t_base, t_yaw, t_min_, t_max_);
  double shift = 0.0;
  if (alpha < 0.0) {
    // 3. T must change. The yaw scales a for which the spread still fits form an interval [0, a_s]
    //    (the spread is convex in a and fits at 0); on it the needed |shift| is convex in a. Find the
    //    smallest shift (ternary search), then the largest yaw scale that fits with that shift.
    auto spread_at = [&](double a) {
      const Eigen::Vector4d t = t_base + a * t_yaw;
      return t.maxCoeff() - t.minCoeff();
    };
    double a_s = 1.0;
    if (spread_at(1.0) > range) {
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (spread_at(mid) > range ? hi : lo) = mid;
      }
      a_s = lo;
    }
    double lo = 0.0, hi = a_s;
    for (int it = 0; it < 80; ++it) {
      const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
      const double g1 = std::abs(MinShift(t_base + m1 * t_yaw, t_min_, t_max_));
      const double g2 = std::abs(MinShift(t_base + m2 * t_yaw, t_min_, t_max_));
      (g1 <= g2 ? hi : lo) = g1 <= g2 ? m2 : m1;
    }
    const double a_star = 0.5 * (lo + hi);
    shift = MinShift(t_base + a_star * t_yaw, t_min_, t_max_);
    r.thrust_shifted = shift != 0.0;
    alpha = std::max(0.0, MaxAlpha(t_base.array() + shift, t_yaw, t_min_, t_max_));
  }
  r.yaw_scale = alpha;
  const Eigen::Vector4d t = (t_base.array() + shift).matrix() + alpha * t_yaw;

  // Round-off of the steps above may leave a rotor 1e-16 outside; the limits are hard.
  r.thrusts_N = t.cwiseMax(t_min_).cwiseMin(t_max_);
  r.achieved_wrench = M_ * r.thrusts_N;
  return r.thrusts_N;
}

}  // namespace tabv::model
