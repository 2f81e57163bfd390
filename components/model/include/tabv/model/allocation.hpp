#pragma once
/// @file
/// Rotor allocation of paper eq. 3: u = [T, tau_x, tau_y, tau_z] = M t for rotor thrusts t (PX4
/// quad-X order, see vehicle_params.hpp), and its inverse with saturation.
///
/// Saturation policy of thrusts_from_wrench() (priority: roll/pitch torque, then collective thrust,
/// then yaw torque):
///  0. A demand whose rotor thrusts M^-1 u are all inside [t_min, t_max] is returned exactly.
///  1. If the spread max - min of the roll/pitch part M^-1 [0, tau_x, tau_y, 0] exceeds the rotor range
///     t_max - t_min, the roll/pitch torque is scaled down (same direction) until it just fits.
///  2. If T and the roll/pitch torque fit together with some yaw scale in [0, 1], the largest such
///     scale is used (only yaw gives way).
///  3. Otherwise all four rotors are shifted by the same amount (this changes only T, never the
///     torques), by the smallest shift possible for any yaw scale in [0, 1], and then the largest yaw
///     scale that fits with that shift is used.
/// The yaw torque is never increased nor reversed.
/// A demand inside the limits is returned exactly (saturated = false).

#include <Eigen/Core>

#include "tabv/model/vehicle_params.hpp"

namespace tabv::model {

/// What thrusts_from_wrench() did.
struct AllocationResult {
  Eigen::Vector4d thrusts_N = Eigen::Vector4d::Zero();        ///< rotor thrusts t1..t4, within the limits
  Eigen::Vector4d achieved_wrench = Eigen::Vector4d::Zero();  ///< M * thrusts_N = [T, tau_B]
  bool saturated = false;                                     ///< true if the demand was changed at all
  double roll_pitch_scale = 1.0;                              ///< factor applied to tau_x, tau_y (1 = untouched)
  bool thrust_shifted = false;                                ///< true if T was changed to keep the roll/pitch torque
  double yaw_scale = 1.0;                                     ///< factor applied to tau_z (1 = untouched)
};

/// Allocation matrix M of paper eq. 3 and its inverse, built from VehicleParams.
class Allocation {
 public:
  /// Throws std::invalid_argument if params are not valid.
  explicit Allocation(const VehicleParams& params);

  /// u = [T, tau_x, tau_y, tau_z] = M t (N, N m).
  Eigen::Vector4d wrench_from_thrusts(const Eigen::Vector4d& thrusts_N) const { return M_ * thrusts_N; }
  /// t = M^-1 u without any limits (may be negative or above the maximum).
  Eigen::Vector4d thrusts_from_wrench_unlimited(const Eigen::Vector4d& wrench) const { return M_inv_ * wrench; }
  /// Rotor thrusts for u with the saturation policy above; returns out->thrusts_N. out must not be null.
  Eigen::Vector4d thrusts_from_wrench(const Eigen::Vector4d& wrench, AllocationResult* out) const;

  const Eigen::Matrix4d& M() const { return M_; }
  const Eigen::Matrix4d& M_inverse() const { return M_inv_; }
  double rotor_thrust_min_N() const { return t_min_; }
  double rotor_thrust_max_N() const { return t_max_; }

 private:
  Eigen::Matrix4d M_;
  Eigen::Matrix4d M_inv_;
  double t_min_;
  double t_max_;
};

}  // namespace tabv::model
