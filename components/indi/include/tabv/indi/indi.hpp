#pragma once
/// @file
/// Incremental nonlinear dynamic inversion (INDI), the inner angular loop of paper Sec. V-B
/// (eqs. 34-37, after Sun et al. 2022), with the rotor allocation of eq. 3. Runs at the IMU rate.
///
/// Ports (for the component adapter):
///   in   control command {T, tau_B, alpha_B, mode} (NMPC, 200 Hz)   set_command()
///   in   IMU gyro w_B (1 kHz) + latest measured rotor speeds         update()
///   out  rotor thrust command t1..t4 [N] (1 kHz) + status             update() -> IndiOutput
///
/// Algorithm, every update() (J = diag(inertia) of VehicleParams, T_s = 1 / rate_hz):
///  1. Measured rotor torque: t_i = c_t rpm_i^2, [T_m, tau_m] = M t (eq. 3).
///  2. The gyro w and tau_m pass through the same second-order Butterworth low-pass (cutoff_hz),
///     giving w_hat and tau_hat; the angular acceleration is the backward difference of the
///     filtered gyro, alpha_hat = (w_hat_k - w_hat_{k-1}) / T_s.
///  3. External torque estimate (eq. 34): tau_e = J alpha_hat - tau_hat + w_hat x J w_hat.
///  4. Commanded torque (eq. 37): tau_indi = tau_hat + J (alpha_des - alpha_hat), with alpha_des the
///     command's desired angular acceleration (eq. 36: J^-1 (tau_B - w x J w), computed by the NMPC).
///     When alpha_des and tau_B are consistent (eq. 36), tau_indi - tau_B = -tau_e: INDI adds the
///     negated external-torque estimate to the NMPC torque. This compensation c = tau_indi - tau_B is
///     bounded per axis (the mode's *_max_compensation_*_Nm) and tau_d = tau_B + c.
///  5. [T, tau_d] -> four rotor thrusts with the model library's saturation policy
///     (model::Allocation::thrusts_from_wrench: roll/pitch first, then T, then yaw).
/// Because tau_hat is the *measured* torque, the loop has no integrator that can wind up under
/// rotor saturation: a saturated rotor shows up in tau_hat. With the plant inertia J_p instead of
/// J, the loop gain of the increment is |H A (1 - J/J_p)| < 1 (H filter, A motor lag), so INDI is
/// stable for any inertia error below 100 %.
///
/// Ground contact (terrestrial mode): the compensation is an integrator in disguise. On an axis
/// the ground holds, alpha_hat stays zero whatever the rotors do, so any alpha_des != 0 (model error
/// in the NMPC's terrestrial prediction, a wheel bump) grows tau_indi without bound until the
/// rotors saturate, and the estimate "tau_e" is the ground reaction, which is not a disturbance.
/// Per axis, therefore:
///  - roll: held by the two wheels' normal forces. Not compensated (bound 0: the NMPC torque goes to
///    the allocation unchanged), so INDI never pushes one side of the vehicle into the ground.
///  - pitch: free about the passive wheel axle, exactly as in flight (the ground adds no pitch
///    reaction except rolling resistance and a centre-of-mass offset, which are disturbances).
///    Compensated with the aerial bound.
///  - yaw: free (the wheels roll in opposite directions), but resisted by differential rolling
///    resistance and scrub, which the NMPC model omits. Compensated, with a small bound (default
///    0.05 N m, about twice the rolling-resistance yaw torque of the default vehicle at half thrust)
///    so a blocked wheel cannot wind the yaw command up to the full yaw authority.
/// On a mode change the bounds move to the new mode's values at compensation_bound_rate_Nm_per_s, so
/// lift-off switches the roll compensation on smoothly (tau_hat has kept tracking the rotors, so
/// there is no stored state to reset).
///
/// Safe behaviour:
///  - pass-through (enabled = false): tau_d = tau_B, state kPassThrough.
///  - gyro or rotor-speed data missing, stale (> sensor_timeout_s), non-finite or implausible: a
///    rejected sample is replaced by the last good one (both filters keep stepping, so they stay
///    synchronous); once a stream is stale, INDI falls back to pass-through (kSensorFallback) and the
///    stream's filter restarts from the first fresh sample.
///  - no valid control command for more than stale_command_timeout_s (or none yet): the safe command
///    (kSafeCommand). Terrestrial (or no command ever): T = 0, tau = 0, i.e. the rotors stop and the
///    vehicle rests on its wheels. Aerial: T = fallback_thrust_ratio m g (a slow descent) and rate
///    damping alpha_des = -fallback_rate_damping_per_s w_hat through INDI; this levels nothing (INDI has
///    no attitude), it only keeps the vehicle from spinning up while the NMPC is gone.
///  - set_command() rejects a command with a non-finite field (the previous one stays in force and
///    keeps ageing). Nothing non-finite can reach the rotors; the output is always in
///    [rotor_thrust_min_N, rotor_thrust_max_N].
/// set_command() and update() do not allocate.

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tabv/indi/indi_params.hpp"
#include "tabv/indi/low_pass_filter.hpp"
#include "tabv/model/allocation.hpp"
#include "tabv/model/dynamics.hpp"
#include "tabv/model/vehicle_params.hpp"

namespace tabv::indi {

/// The outer loop's (NMPC's) command, paper Sec. V-A / eq. 36.
struct IndiCommand {
  double thrust_N = 0.0;                                     ///< collective thrust T
  Eigen::Vector3d torque_B_Nm = Eigen::Vector3d::Zero();     ///< tau_B (used by pass-through)
  Eigen::Vector3d alpha_B_radps2 = Eigen::Vector3d::Zero();  ///< desired angular acceleration
  model::Mode mode = model::Mode::kTerrestrial;
};

/// One IMU-rate input.
struct IndiMeasurement {
  double t_s = 0.0;                                        ///< time of the gyro sample (update time)
  Eigen::Vector3d gyro_B_radps = Eigen::Vector3d::Zero();  ///< measured angular rate w_B
  std::array<double, 4> rotor_speed_rpm{};                 ///< latest measured rotor speeds (eq. 3 order)
  /// Time of the rotor-speed sample, same clock as t_s; -inf = never received.
  double rotor_speed_stamp_s = -std::numeric_limits<double>::infinity();
};

/// What produced the rotor thrusts of one update().
enum class IndiState {
  kIndi,            ///< eq. 37 on the fresh command
  kPassThrough,     ///< enabled = false: command torque straight to the allocation
  kSensorFallback,  ///< gyro or rotor speeds unusable: pass-through of the command torque
  kSafeCommand,     ///< no fresh control command: the safe command (see the file comment)
};
const char* ToString(IndiState state);

/// Result of set_command().
enum class CommandCheck { kAccepted, kRejectedNonFinite, kRejectedTime };
const char* ToString(CommandCheck check);

/// Everything one update() did. Fixed size; message points to a string literal.
struct IndiStatus {
  IndiState state = IndiState::kSafeCommand;
  model::Mode mode = model::Mode::kTerrestrial;  ///< mode whose policy was applied
  bool command_fresh = false;
  double command_age_s = std::numeric_limits<double>::infinity();  ///< inf = none yet
  bool gyro_accepted = false;                                      ///< this update's gyro sample was used
  bool gyro_fresh = false;                                         ///< a good gyro sample within sensor_timeout_s
  bool rotor_speed_accepted = false;                               ///< this update's rotor speeds were used
  bool rotor_speed_fresh = false;
  /// Per axis: the INDI compensation hit its bound this update.
  std::array<bool, 3> compensation_limited{false, false, false};
  Eigen::Vector3d compensation_bound_B_Nm = Eigen::Vector3d::Zero();  ///< bounds in force
  Eigen::Vector3d w_hat_B_radps = Eigen::Vector3d::Zero();            ///< filtered gyro
  Eigen::Vector3d alpha_hat_B_radps2 = Eigen::Vector3d::Zero();       ///< from the filtered gyro
  Eigen::Vector3d tau_hat_B_Nm = Eigen::Vector3d::Zero();             ///< filtered rotor torque
  Eigen::Vector3d tau_ext_B_Nm = Eigen::Vector3d::Zero();             ///< eq. 34 estimate
  Eigen::Vector4d wrench_demand = Eigen::Vector4d::Zero();            ///< [T, tau_d] sent to allocation
  model::AllocationResult allocation;                                 ///< what the allocation did
  // Totals since construction.
  std::uint64_t updates = 0;               ///< update() calls
  std::uint64_t commands_rejected = 0;     ///< set_command() calls that were rejected
  std::uint64_t gyro_rejected = 0;         ///< updates whose gyro sample was rejected
  std::uint64_t rotor_speed_rejected = 0;  ///< updates whose rotor speeds were implausible
  std::uint64_t safe_command_updates = 0;  ///< updates that produced the safe command
  const char* message = "";                ///< the most important condition in words ("" when all is well)
};

/// Output of one update().
struct IndiOutput {
  std::array<double, 4> rotor_thrust_N{};  ///< always finite and within the rotor limits
  IndiStatus status;
};

/// The INDI inner loop. Holds the filters and the latest command; not thread-safe (one owner).
class Indi {
 public:
  /// Throws std::invalid_argument naming the field if vehicle or params are invalid.
  Indi(const model::VehicleParams& vehicle, const IndiParams& params);

  /// Stores a new control command, received at t_s (same clock as update()). A command with a
  /// non-finite field, or a non-finite t_s, is rejected and the previous command stays.
  CommandCheck set_command(const IndiCommand& command, double t_s);

  /// One IMU-rate step: filters the measurements and computes the rotor thrusts.
  void update(const IndiMeasurement& measurement, IndiOutput* out);

  /// Forgets the command and the filter states (as after construction); totals are kept.
  void reset();

  const IndiParams& params() const { return params_; }
  const model::VehicleParams& vehicle() const { return vehicle_; }
  const model::Allocation& allocation() const { return allocation_; }

 private:
  Eigen::Vector3d target_bound(model::Mode mode) const;

  model::VehicleParams vehicle_;
  IndiParams params_;
  model::Allocation allocation_;
  Eigen::Vector3d inertia_;  // diag(J)
  double period_s_;

  ButterworthLowPass3 gyro_filter_;
  ButterworthLowPass3 torque_filter_;
  bool gyro_started_ = false;  // filter holds a good sample
  bool torque_started_ = false;
  double last_gyro_t_s_ = 0.0;  // time of the last good sample (valid when *_started_)
  double last_torque_t_s_ = 0.0;
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();  // last good input (held on a bad one)
  Eigen::Vector3d last_torque_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_hat_prev_ = Eigen::Vector3d::Zero();

  bool have_command_ = false;
  IndiCommand command_;
  double command_t_s_ = 0.0;
  model::Mode last_mode_ = model::Mode::kTerrestrial;
  bool bound_started_ = false;
  Eigen::Vector3d bound_ = Eigen::Vector3d::Zero();

  std::array<double, 4> last_output_{};  // finite, within limits
  IndiStatus totals_;                    // counters carried between updates
};

}  // namespace tabv::indi
