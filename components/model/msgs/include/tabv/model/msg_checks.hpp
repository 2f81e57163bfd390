#pragma once
/// Checks of incoming messages, for component adapters: each returns nothing when the sample is
/// usable, else why not, naming the field at fault ("p_W.x = nan is not finite",
/// "header.stamp_ns = 9e+09 s is 9e+09 s ahead of the clock"). A component rejects such a sample,
/// keeps its last good output or falls back to its safe behaviour, says so on its status topic
/// (with the topic: "odom rejected: ...") and counts the rejections (InputRejections).
///
/// The bounds are far beyond anything the vehicle or the simulator produces: they catch broken
/// senders (a 1e9 m position, a 1e6 N thrust, a stamp from another clock), not unusual states.
#include <cstdint>
#include <optional>
#include <string>

#include "tabv/msgs.hpp"

namespace tabv::model {

/// Why a sample is not usable; empty when it is.
using InputError = std::optional<std::string>;

struct InputLimits {
  double max_position_m = 1e5;             ///< |p_W| per axis, goals and trajectory positions too
  double max_speed_mps = 1e3;              ///< |v_W| per axis
  double max_angular_rate_radps = 1e3;     ///< |w_B|, |gyro_B| per axis
  double max_accel_mps2 = 1e4;             ///< |accel_B| per axis
  double max_thrust_N = 1e3;               ///< collective thrust of a control command (>= 0)
  double max_rotor_thrust_N = 1e2;         ///< one rotor's thrust command (>= 0)
  double max_torque_Nm = 1e3;              ///< |torque_B| per axis
  double max_alpha_radps2 = 1e5;           ///< |alpha_B| per axis
  double max_rotor_speed_rpm = 1e6;        ///< |speed_rpm|
  double max_quaternion_norm_error = 0.5;  ///< | |q| - 1 |
  /// A stamp later than the component's clock by more than this is from the future (another clock,
  /// or a broken sender): the simulator's samples are at most a thread hop ahead of /clock.
  int64_t max_stamp_ahead_ns = 1'000'000'000;
  /// A streamed sample (odometry, IMU, commands) older than the clock by more than this is from the
  /// far past. Latched topics (goal, trajectory, map) are checked for the future only: a late
  /// subscriber gets an old sample by design.
  int64_t max_stamp_behind_ns = 10'000'000'000;
  uint32_t max_trajectory_pieces = 1000;
  double max_piece_duration_s = 3600.0;
  double max_coefficient = 1e6;  ///< |coeffs[k]| of a trajectory piece, m / s^k
  double max_tolerance_m = 1e3;  ///< a goal's tolerance
};

/// The stamp against the component's clock `now_ns`: negative, more than max_stamp_ahead_ns ahead,
/// or (when `check_past`) more than max_stamp_behind_ns behind is an error ("header.stamp_ns ...").
InputError check_stamp(int64_t stamp_ns, int64_t now_ns, const InputLimits& limits, bool check_past = true);

/// Position, velocity, angular rate finite and within the limits; the quaternion finite and of norm
/// near 1; a known mode. Fields only: check the stamp with check_stamp.
InputError check_odometry(const tabv_msgs_Odometry& m, const InputLimits& limits);
InputError check_imu(const tabv_msgs_Imu& m, const InputLimits& limits);
InputError check_control_command(const tabv_msgs_ControlCommand& m, const InputLimits& limits);
/// Each rotor's thrust finite and in [-max_rotor_thrust_N, max_rotor_thrust_N] (the simulator clamps a
/// command a little outside the vehicle's range; this rejects one that is absurd).
InputError check_rotor_thrust_command(const tabv_msgs_RotorThrustCommand& m, const InputLimits& limits);
InputError check_rotor_speeds(const tabv_msgs_RotorSpeeds& m, const InputLimits& limits);
/// At least one and at most max_trajectory_pieces pieces; durations in (0, max_piece_duration_s];
/// coefficients finite and within max_coefficient; start_time_ns not negative. The rest (modes,
/// directions, yaw policy) is trajectory_from_msg's.
InputError check_trajectory(const tabv_msgs_Trajectory& m, const InputLimits& limits);
/// p_W finite and within max_position_m, a finite heading when it has one, a tolerance in
/// (0, max_tolerance_m].
InputError check_goal(const tabv_msgs_Goal& m, const InputLimits& limits);

/// The rejections on one input: counts them and says which to report, so that a flood of bad
/// samples (1 kHz) does not flood the status topic: the first 20, then every 1000th.
class InputRejections {
 public:
  /// Counts one; true when it should be reported.
  bool add() {
    ++count_;
    return count_ <= 20 || count_ % 1000 == 0;
  }
  double count() const { return static_cast<double>(count_); }

 private:
  uint64_t count_ = 0;
};

}  // namespace tabv::model
