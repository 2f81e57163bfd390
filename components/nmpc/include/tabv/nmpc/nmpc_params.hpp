#pragma once
/// @file
/// Parameters of the NMPC tracking controller (paper Sec. V-A, eqs. 30-33, Table II).

#include <string>

#include <Eigen/Core>

namespace tabv {
namespace nmpc {

/// NMPC parameters. Defaults: the paper's N = 20, dt = 70 ms, 200 Hz and the Table II weights.
/// Weights multiply squared SI errors (m, quaternion components, m/s, rad/s, N, N m) in the cost of
/// eq. 30; they are given per component, as in Table II.
struct NmpcParams {
  // --- horizon and rate -----------------------------------------------------------------------
  int horizon_steps = 20;          ///< N, shooting intervals (paper: 20)
  double step_s = 0.07;            ///< dt, length of one interval, s (paper: 70 ms)
  double control_rate_hz = 200.0;  ///< tick rate; the preparation phase targets t + 1 / rate

  // --- cost of eq. 30, weights of Table II -----------------------------------------------------
  Eigen::Vector3d weight_position = Eigen::Vector3d(8000.0, 8000.0, 300.0);       ///< W_x,p
  Eigen::Vector4d weight_attitude = Eigen::Vector4d(400.0, 400.0, 400.0, 400.0);  ///< W_x,q (w x y z)
  Eigen::Vector3d weight_velocity = Eigen::Vector3d(100.0, 100.0, 100.0);         ///< W_x,v
  Eigen::Vector3d weight_angular_velocity = Eigen::Vector3d(10.0, 10.0, 50.0);    ///< W_x,w
  double weight_thrust = 0.5;                                                     ///< W_u,T
  double weight_torque_xy = 0.1;                                                  ///< W_u,tau_xy
  double weight_torque_z = 0.2;                                                   ///< W_u,tau_z
  /// Terminal weight W_N = terminal_weight_scale * W_x (the paper uses W_x, i.e. 1).
  double terminal_weight_scale = 1.0;

  /// Largest stage-0 position error the controller tracks: a reference farther away is moved
  /// towards the vehicle (as a whole) until it is this far, m. Keeps one RTI step per tick in its
  /// convergence region after jumps of the reference.
  double max_position_error_m = 2.0;

  // --- constraints -----------------------------------------------------------------------------
  /// Keep the normal force of terrestrial stages at least this large: T z_B,z <= m g - value, N.
  /// Ground contact and zero lateral velocity (eqs. 32-33) hold by construction of the model's
  /// terrestrial dynamics; this is the remaining inequality (F_n >= 0). The default margin (about
  /// 5 % of the weight) absorbs the attitude change while a command is held between ticks and the
  /// linearisation error of the row; with 0 an active row lets the wheels lift off by a hair.
  double min_normal_force_N = 0.5;
  bool enable_normal_force_constraint = true;  ///< add the F_n rows in terrestrial stages

  // --- solver ----------------------------------------------------------------------------------
  int max_qp_iterations = 500;  ///< active-set changes per QP
  /// Re-run the preparation inside compute() when the tick time differs from the prepared time by
  /// more than this, s.
  double prepare_time_tolerance_s = 0.001;
  /// Re-initialise the iterate from the reference when the shift exceeds this, s.
  double max_shift_s = 0.2;

  // --- failure handling ------------------------------------------------------------------------
  double stale_state_timeout_s = 0.05;  ///< a state older than this (t_now - stamp) is stale, s
  double max_cost = 1e9;                ///< a cost of eq. 30 above this counts as diverged
  /// The shifted previous solution is used as a fallback for at most this long after the last
  /// good solve (and never past its horizon), s.
  double fallback_max_age_s = 0.3;
  double safe_attitude_gain_radps2 = 60.0;  ///< safe hover command: tilt error -> angular acc, 1/s^2
  double safe_rate_gain_radps = 12.0;       ///< safe hover command: rate damping, 1/s

  /// True if every field is in range; otherwise writes "NmpcParams.<field>: <reason>" to *error.
  bool IsValid(std::string* error) const;

  /// Calls visitor(name, field) for every field, in declaration order, so that loaders (YAML),
  /// printers and tools see one list. Field types: int, double, bool, Eigen::Vector3d, Eigen::Vector4d.
  template <typename Visitor>
  void VisitFields(Visitor&& visitor) {
    visitor("horizon_steps", horizon_steps);
    visitor("step_s", step_s);
    visitor("control_rate_hz", control_rate_hz);
    visitor("weight_position", weight_position);
    visitor("weight_attitude", weight_attitude);
    visitor("weight_velocity", weight_velocity);
    visitor("weight_angular_velocity", weight_angular_velocity);
    visitor("weight_thrust", weight_thrust);
    visitor("weight_torque_xy", weight_torque_xy);
    visitor("weight_torque_z", weight_torque_z);
    visitor("terminal_weight_scale", terminal_weight_scale);
    visitor("max_position_error_m", max_position_error_m);
    visitor("min_normal_force_N", min_normal_force_N);
    visitor("enable_normal_force_constraint", enable_normal_force_constraint);
    visitor("max_qp_iterations", max_qp_iterations);
    visitor("prepare_time_tolerance_s", prepare_time_tolerance_s);
    visitor("max_shift_s", max_shift_s);
    visitor("stale_state_timeout_s", stale_state_timeout_s);
    visitor("max_cost", max_cost);
    visitor("fallback_max_age_s", fallback_max_age_s);
    visitor("safe_attitude_gain_radps2", safe_attitude_gain_radps2);
    visitor("safe_rate_gain_radps", safe_rate_gain_radps);
  }
  /// Const overload of VisitFields (fields passed as const references).
  template <typename Visitor>
  void VisitFields(Visitor&& visitor) const {
    const_cast<NmpcParams*>(this)->VisitFields(
        [&visitor](const char* name, const auto& field) { visitor(name, field); });
  }
};

}  // namespace nmpc
}  // namespace tabv
