#pragma once
/// @file
/// The paper's comparison controller (Sec. VI-B, "our previous controller", Zhang et al. RA-L 2022):
/// a cascaded quadrotor controller of the px4ctrl / PX4 kind with the terrestrial additions of the
/// previous TABV work (design/notes/control-anchors.md Sec. 5). Unlike the NMPC it knows nothing of
/// the wheels' dynamics; it treats the vehicle as a quadrotor whose thrust is capped on the ground.
///
/// Ports (for the component adapter):
///   in   odometry {p_W, q_WB, v_W, w_B, on_ground} (200 Hz)   update_outer()
///   in   reference {p, v, a, psi, psi_dot, w_B, mode} (from the planner's trajectory)  update_outer()
///   in   IMU gyro w_B (1 kHz)                                  update_inner()
///   out  rotor thrust command t1..t4 [N] (1 kHz)               update_inner() -> CascadedOutput
///
/// Outer loop, at the odometry rate (px4ctrl):
///   a_des = a_ref + Kv (v_ref - v) + Kp (p_ref - p)   (feedback part clamped to max_feedback_accel)
///   aerial:       T_z = m (a_des,z + g)
///   terrestrial:  T_z = min(m (a_des,z + g), ground_vertical_thrust_ratio m g)  (wheels stay loaded)
///   small-angle attitude in the current heading psi (g_eff = T_z / m; px4ctrl uses g in the air):
///     pitch = (a_x cos psi + a_y sin psi) / g_eff,  roll = (a_x sin psi - a_y cos psi) / g_eff,
///     tilt clamped to max_tilt_rad (on the ground also to ground_max_tilt_rad, below rotor strike);
///     on the ground roll = 0 (the axle holds roll; the lateral part of a_des cannot be produced by
///     tilting and is left to the wheels' side friction).
///   yaw setpoint = the reference heading, which follows the velocity (eq. 8 of the reference; the
///     previous planner's traj_server did the same); its rate psi_dot is fed forward only with
///     yaw_rate_feedforward (off: px4ctrl's attitude-setpoint interface carries no rates).
///   q_des = Rz(psi_des) Ry(pitch) Rx(roll).
/// Hard mode switch (the previous planner's ground_judge = 0.1 m):
///   terrestrial -> aerial when the reference is mode_switch_height_m above the contact height;
///   aerial -> terrestrial when the reference is below that height and the vehicle touches the
///   ground (odometry on_ground) or is below it too. Nothing blends across the switch.
///
/// Inner loops, at the IMU rate (PX4 mc_att_control / mc_rate_control):
///   attitude estimate = the last odometry attitude propagated with the gyro;
///   q_e = q^-1 q_des (shortest), w_des = K_att 2 vec(q_e) [+ psi_dot z_B][+ w_ref], clamped;
///   alpha = Kp (w_des - w) + I - Kd d/dt(w_filtered),  I += Ki (w_des - w) dt (clamped; roll/pitch
///   integrators reset at a mode switch, roll frozen at 0 on the ground);
///   tau = J alpha + w x J w;  T = T_z / max(z_B,z, cos max_tilt) (tilt compensation);
///   rotor thrusts from [T, tau] with the model's allocation and saturation policy (eq. 3).
///
/// update_outer() and update_inner() do not allocate.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tabv/baseline/cascaded_params.hpp"
#include "tabv/indi/low_pass_filter.hpp"
#include "tabv/model/allocation.hpp"
#include "tabv/model/dynamics.hpp"
#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"

namespace tabv::baseline {

/// What the cascaded controller tracks at one time (a planner trajectory sample).
struct CascadedReference {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< position, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity, m/s
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< acceleration (feed-forward), m/s^2
  double psi_rad = 0.0;                           ///< heading (along the velocity)
  double psi_dot_radps = 0.0;                     ///< heading rate
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  ///< reference body rates (used with body_rate_feedforward)
  model::Mode mode = model::Mode::kTerrestrial;   ///< the trajectory piece's mode (informational)
};

/// The reference of a trajectory sample (model::Trajectory::evaluate()).
CascadedReference ReferenceFromSample(const model::TrajectorySample& sample);

/// State estimate at the odometry rate.
struct CascadedOdometry {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  bool on_ground = true;  ///< wheel contact
};

/// Result of one update_inner().
struct CascadedOutput {
  std::array<double, 4> rotor_thrust_N{};                   ///< always finite and within the rotor limits
  Eigen::Vector4d wrench_demand = Eigen::Vector4d::Zero();  ///< [T, tau_B] sent to the allocation
  model::AllocationResult allocation;
  Eigen::Vector3d w_des_B = Eigen::Vector3d::Zero();  ///< rate setpoint
  model::Mode mode = model::Mode::kTerrestrial;       ///< the controller's mode
  bool active = false;  ///< false until the first update_outer() (rotors at the minimum then)
};

/// The cascaded controller; see the file comment. Not thread-safe (one owner).
class CascadedController {
 public:
  /// Throws std::invalid_argument naming the field if vehicle or params are invalid.
  CascadedController(const model::VehicleParams& vehicle, const CascadedParams& params);

  /// Outer loop: new odometry and the reference at its time. Non-finite input is ignored (the
  /// previous setpoint stays).
  void update_outer(const CascadedOdometry& odometry, const CascadedReference& reference);

  /// Inner loops: one gyro sample at t_s (IMU rate). Writes the rotor thrusts to *out.
  void update_inner(const Eigen::Vector3d& gyro_B, double t_s, CascadedOutput* out);

  /// Forgets the setpoints, integrators and filters (as after construction).
  void reset();

  model::Mode mode() const { return mode_; }
  int mode_switches() const { return mode_switches_; }
  const Eigen::Quaterniond& attitude_setpoint() const { return q_des_; }
  const Eigen::Vector3d& desired_acceleration_W() const { return a_des_; }
  double vertical_thrust_N() const { return thrust_z_N_; }
  const CascadedParams& params() const { return params_; }
  const model::VehicleParams& vehicle() const { return vehicle_; }

 private:
  model::VehicleParams vehicle_;
  CascadedParams params_;
  model::Allocation allocation_;
  Eigen::Vector3d inertia_;
  double dt_inner_s_;
  indi::ButterworthLowPass3 d_filter_;

  bool active_ = false;
  model::Mode mode_ = model::Mode::kTerrestrial;
  int mode_switches_ = 0;
  // Outer-loop setpoints.
  Eigen::Quaterniond q_des_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d a_des_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_ff_B_ = Eigen::Vector3d::Zero();  // body-rate feed-forward
  double psi_dot_ff_ = 0.0;
  double thrust_z_N_ = 0.0;
  // Attitude estimate (odometry, propagated with the gyro).
  Eigen::Quaterniond q_est_ = Eigen::Quaterniond::Identity();
  double t_est_s_ = 0.0;
  bool have_gyro_ = false;
  double t_gyro_s_ = 0.0;
  Eigen::Vector3d w_prev_filtered_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

}  // namespace tabv::baseline
