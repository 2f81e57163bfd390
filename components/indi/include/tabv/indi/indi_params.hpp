#pragma once
/// @file
/// Parameters of the INDI inner loop (see indi.hpp for what each one does in the algorithm).

#include <string>

namespace tabv::indi {

/// INDI parameters. Every field is listed once in visit() with its unit, range and a one-line doc;
/// the config loader (tabv/config/config.hpp), ParamSet::load() and IsValid() all use that list.
struct IndiParams {
  /// Rate of update() calls (the IMU rate). The filters are designed for it and the angular
  /// acceleration is the filtered gyro differenced over 1 / rate_hz.
  double rate_hz = 1000.0;
  /// Cutoff of the second-order Butterworth low-pass on the gyro and on the rotor torque (one value
  /// for both, so they stay synchronous). 12 Hz: ~19 ms low-frequency group delay (the rejection
  /// bandwidth of external torques) and ~0.1 rad/s^2 angular-acceleration noise from an
  /// ADIS16448-class gyro. The noise grows as cutoff^1.5 and shows most on yaw, where the small
  /// yaw lever c_m/c_t turns it into large rotor-thrust differences: in the closed-loop tests 20 Hz
  /// doubles the rotor-command noise of 12 Hz and rejects a 0.02 N m step no better (README).
  double cutoff_hz = 12.0;
  /// false = pass-through: the command torque goes straight to the allocation (for comparisons).
  bool enabled = true;
  /// A control command older than this (or none yet) is replaced by the safe command.
  double stale_command_timeout_s = 0.05;
  /// Gyro or rotor-speed data older than this switch INDI to pass-through until fresh data return.
  double sensor_timeout_s = 0.02;
  /// Gyro samples with a component beyond this are rejected as implausible (2000 deg/s range).
  double gyro_max_radps = 34.9;
  /// Rotor-speed samples beyond this are rejected as implausible.
  double rotor_speed_max_rpm = 30000.0;

  /// Bounds of the INDI compensation (tau_B^d - tau_NMPC, the negated external-torque estimate)
  /// per body axis in aerial mode. Wide enough not to act in normal flight; they cap what a
  /// corrupted estimate can do.
  double aerial_max_compensation_roll_Nm = 0.5;
  double aerial_max_compensation_pitch_Nm = 0.5;
  double aerial_max_compensation_yaw_Nm = 0.1;
  /// The same bounds in terrestrial mode (the ground-contact policy, see indi.hpp): roll 0 (the
  /// wheels hold roll; its reaction torque is not a disturbance), pitch as in flight (the passive
  /// wheels leave pitch free), yaw small (wheel friction is compensated, a blocked wheel is not
  /// fought with the whole yaw authority).
  double terrestrial_max_compensation_roll_Nm = 0.0;
  double terrestrial_max_compensation_pitch_Nm = 0.5;
  double terrestrial_max_compensation_yaw_Nm = 0.05;
  /// After a mode change the bounds move towards the new mode's values at this rate, so a
  /// touchdown or lift-off does not switch the compensation in one step.
  double compensation_bound_rate_Nm_per_s = 10.0;

  /// Safe command in aerial mode (no fresh control command): collective thrust as a fraction of
  /// m g (below 1: a slow descent) and rate damping alpha = -fallback_rate_damping_per_s * w_B.
  double fallback_thrust_ratio = 0.9;
  double fallback_rate_damping_per_s = 10.0;

  /// Lists every field: v(key, field, {unit, min, max, doc}). Compatible with tabv::ParamSet.
  template <class V>
  void visit(V& v) {
    v("rate_hz", rate_hz, {"Hz", 50.0, 10000.0, "update (IMU) rate the filters are designed for"});
    v("cutoff_hz", cutoff_hz, {"Hz", 1.0, 1000.0, "low-pass cutoff on gyro and rotor torque"});
    v("enabled", enabled, {"", {}, {}, "INDI on; false = pass-through of the command torque"});
    v("stale_command_timeout_s", stale_command_timeout_s,
      {"s", 0.0, 10.0, "control command age that triggers the safe command"});
    v("sensor_timeout_s", sensor_timeout_s,
      {"s", 0.0, 10.0, "gyro / rotor-speed age that switches INDI to pass-through"});
    v("gyro_max_radps", gyro_max_radps, {"rad/s", 0.1, 1000.0, "plausibility bound of the gyro"});
    v("rotor_speed_max_rpm", rotor_speed_max_rpm,
      {"rpm", 1.0, 1.0e6, "plausibility bound of the measured rotor speeds"});
    v("aerial_max_compensation_roll_Nm", aerial_max_compensation_roll_Nm,
      {"N m", 0.0, 100.0, "aerial bound of the roll compensation"});
    v("aerial_max_compensation_pitch_Nm", aerial_max_compensation_pitch_Nm,
      {"N m", 0.0, 100.0, "aerial bound of the pitch compensation"});
    v("aerial_max_compensation_yaw_Nm", aerial_max_compensation_yaw_Nm,
      {"N m", 0.0, 100.0, "aerial bound of the yaw compensation"});
    v("terrestrial_max_compensation_roll_Nm", terrestrial_max_compensation_roll_Nm,
      {"N m", 0.0, 100.0, "terrestrial bound of the roll compensation (0: roll not compensated)"});
    v("terrestrial_max_compensation_pitch_Nm", terrestrial_max_compensation_pitch_Nm,
      {"N m", 0.0, 100.0, "terrestrial bound of the pitch compensation"});
    v("terrestrial_max_compensation_yaw_Nm", terrestrial_max_compensation_yaw_Nm,
      {"N m", 0.0, 100.0, "terrestrial bound of the yaw compensation"});
    v("compensation_bound_rate_Nm_per_s", compensation_bound_rate_Nm_per_s,
      {"N m/s", 1.0e-3, 1.0e6, "rate at which the bounds follow a mode change"});
    v("fallback_thrust_ratio", fallback_thrust_ratio,
      {"", 0.0, 1.5, "aerial safe-command thrust as a fraction of m g"});
    v("fallback_rate_damping_per_s", fallback_rate_damping_per_s,
      {"1/s", 0.0, 100.0, "aerial safe-command rate damping gain"});
  }

  /// Constraints between fields (cutoff below the Nyquist frequency of rate_hz, timeouts at least
  /// one update period); writes "<field>: <reason>" and returns false when one fails.
  bool check_consistency(std::string* error) const;
  /// True if every field is in its range and the fields are consistent; otherwise writes
  /// "<field>: <reason>" to *error (if not null).
  bool IsValid(std::string* error) const;
};

}  // namespace tabv::indi
