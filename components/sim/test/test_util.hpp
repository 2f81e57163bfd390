#pragma once
// Test-local helpers: a PD attitude loop through the allocation (paper eq. 3) that holds a pitch,
// a roll of zero and a yaw rate, used to drive the plant in the ground tests. It uses the true
// state: these are physics tests, not controller tests.
#include <algorithm>
#include <cmath>

#include "tabv/model/allocation.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/sim/simulator.hpp"

namespace tabv::sim::test {

inline double roll_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}
inline double pitch_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
}
inline double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

/// Velocity of the body origin in B.
inline Eigen::Vector3d velocity_B(const TrueState& x) { return x.q_WB.conjugate() * x.v_W; }

struct AttitudeHold {
  explicit AttitudeHold(const model::VehicleParams& v) : vehicle(v), allocation(v) {}

  /// Collective thrust T, pitch and roll references, and either a yaw-rate reference or (if
  /// yaw_torque is set) a fixed yaw torque.
  std::array<double, 4> command(const TrueState& x, double thrust_N, double pitch_ref, double yaw_rate_ref,
                                double roll_ref = 0.0, const double* yaw_torque = nullptr) const {
    const Eigen::Vector3d J = vehicle.inertia_diag_kgm2;
    Eigen::Vector4d u;
    u[0] = thrust_N;
    u[1] = J.x() * (kp * (roll_ref - roll_of(x.q_WB)) - kd * x.w_B.x());
    u[2] = J.y() * (kp * (pitch_ref - pitch_of(x.q_WB)) - kd * x.w_B.y());
    u[3] = yaw_torque != nullptr ? *yaw_torque : J.z() * kr * (yaw_rate_ref - x.w_B.z());
    model::AllocationResult r;
    const Eigen::Vector4d t = allocation.thrusts_from_wrench(u, &r);
    return {t[0], t[1], t[2], t[3]};
  }

  model::VehicleParams vehicle;
  model::Allocation allocation;
  double kp = 400.0;  // 1/s^2 (20 rad/s bandwidth, critically damped with kd = 40)
  double kd = 40.0;
  double kr = 20.0;
};

/// SimParams for physics tests: no sensor noise, no camera.
inline SimParams quiet_params() {
  SimParams p;
  p.imu.gyro_noise_density_radps_per_sqrt_hz = 0.0;
  p.imu.gyro_bias_random_walk_radps2_per_sqrt_hz = 0.0;
  p.imu.gyro_turn_on_bias_sigma_radps = 0.0;
  p.imu.accel_noise_density_mps2_per_sqrt_hz = 0.0;
  p.imu.accel_bias_random_walk_mps3_per_sqrt_hz = 0.0;
  p.imu.accel_turn_on_bias_sigma_mps2 = 0.0;
  p.rotor_speed.noise_sigma_rpm = 0.0;
  p.depth.enabled = false;
  return p;
}

}  // namespace tabv::sim::test
