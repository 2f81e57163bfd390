#pragma once
/// @file
/// Parameters of the cascaded baseline controller (cascaded.hpp): the paper's "previous controller"
/// (Zhang et al. RA-L 2022, rebuilt after the FAST Lab's px4ctrl and PX4's attitude/rate loops, see
/// design/notes/control-anchors.md Sec. 5). Gains are in acceleration units, so they are independent
/// of the vehicle's mass and inertia.

#include <string>

namespace tabv::baseline {

/// Cascaded controller parameters. Every field is listed once in visit() with unit, range and doc
/// (for the config loader and the runtime's ParamSet::load()); IsValid() checks the ranges and the cross-field
/// conditions and names the field at fault.
///
/// Defaults: px4ctrl's structure (attitude and thrust setpoints to a PX4-style attitude/rate loop,
/// no body-rate feed-forward), with the gains tuned on the benchmark's 2-D lemniscate by
/// tune_cascaded (coordinate descent from px4ctrl / PX4's defaults, tuning seeds 100 and 101 which the
/// benchmark does not report, every loop damped >= 0.7, rate gains <= 40 1/s); README gives the steps.
struct CascadedParams {
  // --- outer loop (odometry rate): a_des = a_ref + Kv (v_ref - v) + Kp (p_ref - p) --------------
  double outer_rate_hz = 200.0;  ///< odometry rate the outer loop runs at (for bookkeeping only)
  double kp_xy_per_s2 = 6.0;     ///< horizontal position gain Kp (px4ctrl: 1.5)
  double kp_z_per_s2 = 6.0;      ///< vertical position gain (px4ctrl: 1.5)
  double kv_xy_per_s = 5.88;     ///< horizontal velocity gain Kv (px4ctrl: 1.5); damping 1.2 with Kp
  double kv_z_per_s = 5.88;      ///< vertical velocity gain (px4ctrl: 1.5)
  /// The feedback part Kv e_v + Kp e_p of a_des is clamped to this norm.
  double max_feedback_accel_mps2 = 6.0;
  /// Largest commanded tilt (px4ctrl: 30 deg).
  double max_tilt_rad = 0.5236;

  // --- attitude loop (IMU rate): w_des = K_att e_att (+ reference rates) -----------------------
  double inner_rate_hz = 1000.0;              ///< IMU rate of the attitude/rate loop
  double attitude_p_roll_pitch_per_s = 20.0;  ///< PX4 MC_ROLL_P / MC_PITCH_P (PX4: 6.5)
  double attitude_p_yaw_per_s = 20.0;         ///< PX4 MC_YAW_P (PX4: 2.8); yaw steers on the ground
  double max_rate_roll_pitch_radps = 3.84;    ///< PX4 MC_ROLLRATE_MAX 220 deg/s
  double max_rate_yaw_radps = 3.49;           ///< PX4 MC_YAWRATE_MAX 200 deg/s
  /// Adds the reference yaw rate psi_dot to the yaw rate setpoint. px4ctrl's attitude-setpoint
  /// interface ignores body rates, so this is off for the baseline (README: what it would change).
  bool yaw_rate_feedforward = false;
  /// Adds the reference body rates (flatness) to the rate setpoint; off for the same reason.
  bool body_rate_feedforward = false;

  // --- rate loop (IMU rate): PID on w, in angular acceleration, tau = J alpha + w x J w ---------
  double rate_p_roll_pitch_per_s = 39.2;       ///< proportional gain (damping 0.7 with attitude P)
  double rate_i_roll_pitch_per_s2 = 20.0;      ///< integral gain
  double rate_d_roll_pitch = 0.0;              ///< derivative gain (on the filtered measured rate)
  double rate_p_yaw_per_s = 39.2;              ///< proportional gain (damping 0.7 with attitude P)
  double rate_i_yaw_per_s2 = 40.0;             ///< integral gain (wheel friction on the ground)
  double rate_integrator_limit_radps2 = 20.0;  ///< |integral term| per axis
  double d_term_cutoff_hz = 30.0;              ///< low-pass of the rate derivative (PX4 IMU_DGYRO_CUTOFF)

  // --- terrestrial mode --------------------------------------------------------------------------
  /// Cap of the vertical thrust component on the ground as a fraction of m g (below 1 so the wheels
  /// stay loaded): T z_B,z <= ratio m g. 0.5 matches the NMPC's constant terrestrial reference thrust.
  double ground_vertical_thrust_ratio = 0.5;
  /// Largest commanded tilt on the ground. The rotor discs touch the floor at about 32 deg of pitch on
  /// the default vehicle (wheel radius 0.12 m, rotor hub 0.163 m forward, disc radius 0.064 m), so
  /// a designer limits it well below that.
  double ground_max_tilt_rad = 0.4363;  // 25 deg
  /// Hard mode switch (the planner's ground_judge): aerial when the reference is this high above the
  /// contact height; back to terrestrial when the reference is below it and the vehicle touches the
  /// ground or is below it too.
  double mode_switch_height_m = 0.1;

  /// Lists every field: v(key, field, {unit, min, max, doc}). Compatible with tabv::ParamSet.
  template <class V>
  void visit(V& v) {
    v("outer_rate_hz", outer_rate_hz, {"Hz", 1.0, 10000.0, "odometry rate of the outer loop"});
    v("kp_xy_per_s2", kp_xy_per_s2, {"1/s^2", 0.0, 1000.0, "horizontal position gain"});
    v("kp_z_per_s2", kp_z_per_s2, {"1/s^2", 0.0, 1000.0, "vertical position gain"});
    v("kv_xy_per_s", kv_xy_per_s, {"1/s", 0.0, 1000.0, "horizontal velocity gain"});
    v("kv_z_per_s", kv_z_per_s, {"1/s", 0.0, 1000.0, "vertical velocity gain"});
    v("max_feedback_accel_mps2", max_feedback_accel_mps2,
      {"m/s^2", 0.0, 100.0, "norm limit of the feedback acceleration"});
    v("max_tilt_rad", max_tilt_rad, {"rad", 0.01, 1.4, "largest commanded tilt"});
    v("inner_rate_hz", inner_rate_hz, {"Hz", 50.0, 10000.0, "IMU rate of the attitude and rate loops"});
    v("attitude_p_roll_pitch_per_s", attitude_p_roll_pitch_per_s, {"1/s", 0.0, 1000.0, "roll/pitch attitude gain"});
    v("attitude_p_yaw_per_s", attitude_p_yaw_per_s, {"1/s", 0.0, 1000.0, "yaw attitude gain"});
    v("max_rate_roll_pitch_radps", max_rate_roll_pitch_radps, {"rad/s", 0.01, 100.0, "roll/pitch rate setpoint limit"});
    v("max_rate_yaw_radps", max_rate_yaw_radps, {"rad/s", 0.01, 100.0, "yaw rate setpoint limit"});
    v("yaw_rate_feedforward", yaw_rate_feedforward, {"", {}, {}, "add the reference yaw rate"});
    v("body_rate_feedforward", body_rate_feedforward, {"", {}, {}, "add the reference body rates"});
    v("rate_p_roll_pitch_per_s", rate_p_roll_pitch_per_s, {"1/s", 0.0, 1000.0, "roll/pitch rate P"});
    v("rate_i_roll_pitch_per_s2", rate_i_roll_pitch_per_s2, {"1/s^2", 0.0, 10000.0, "roll/pitch rate I"});
    v("rate_d_roll_pitch", rate_d_roll_pitch, {"", 0.0, 10.0, "roll/pitch rate D"});
    v("rate_p_yaw_per_s", rate_p_yaw_per_s, {"1/s", 0.0, 1000.0, "yaw rate P"});
    v("rate_i_yaw_per_s2", rate_i_yaw_per_s2, {"1/s^2", 0.0, 10000.0, "yaw rate I"});
    v("rate_integrator_limit_radps2", rate_integrator_limit_radps2,
      {"rad/s^2", 0.0, 1000.0, "limit of each rate integral term"});
    v("d_term_cutoff_hz", d_term_cutoff_hz, {"Hz", 1.0, 1000.0, "low-pass of the rate derivative"});
    v("ground_vertical_thrust_ratio", ground_vertical_thrust_ratio,
      {"", 0.0, 0.99, "cap of the vertical thrust on the ground, fraction of m g"});
    v("ground_max_tilt_rad", ground_max_tilt_rad, {"rad", 0.0, 1.4, "largest commanded tilt on the ground"});
    v("mode_switch_height_m", mode_switch_height_m,
      {"m", 0.0, 10.0, "height above the contact height of the hard mode switch"});
  }

  /// True if every field is in its range and consistent (d_term_cutoff_hz below the Nyquist
  /// frequency of inner_rate_hz); otherwise writes "<field>: <reason>" to *error (if not null).
  /// Constraints between fields; writes "<field>: <reason>" and returns false when one fails.
  bool check_consistency(std::string* error) const;
  bool IsValid(std::string* error) const;

  /// Every field as YAML, one "key: value  # unit: doc" line each (for graph files and reports).
  std::string ToYaml() const;
};

}  // namespace tabv::baseline
