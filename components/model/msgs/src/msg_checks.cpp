#include "tabv/model/msg_checks.hpp"

#include "tabv/model/msg_conversions.hpp"

#include <cmath>
#include <cstdio>

namespace tabv::model {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// "field = v is not finite" or "field = v unit is beyond +-limit unit".
InputError check_value(const std::string& field, double v, double limit, const char* unit) {
  if (!std::isfinite(v)) return field + " = " + number(v) + " is not finite";
  if (std::abs(v) > limit) return field + " = " + number(v) + " " + unit + " is beyond +-" + number(limit) + " " + unit;
  return std::nullopt;
}

InputError check_vector(const std::string& field, const tabv_msgs_Vector3& v, double limit, const char* unit) {
  if (InputError e = check_value(field + ".x", v.x, limit, unit)) return e;
  if (InputError e = check_value(field + ".y", v.y, limit, unit)) return e;
  return check_value(field + ".z", v.z, limit, unit);
}

InputError check_mode(const tabv_msgs_Mode& mode) {
  const std::int32_t v = enum_bits(mode);  // not loaded as the enum: any value may come
  if (v != tabv_msgs_MODE_TERRESTRIAL && v != tabv_msgs_MODE_AERIAL)
    return "mode = " + std::to_string(v) + " is no mode";
  return std::nullopt;
}

}  // namespace

InputError check_stamp(int64_t stamp_ns, int64_t now_ns, const InputLimits& limits, bool check_past) {
  const auto s = [](int64_t ns) { return number(static_cast<double>(ns) * 1e-9) + " s"; };
  if (stamp_ns < 0) return "header.stamp_ns = " + s(stamp_ns) + " is negative";
  if (stamp_ns > now_ns && stamp_ns - now_ns > limits.max_stamp_ahead_ns) {
    return "header.stamp_ns = " + s(stamp_ns) + " is " + s(stamp_ns - now_ns) + " ahead of the clock (" + s(now_ns) +
           "): from the future";
  }
  if (check_past && now_ns > stamp_ns && now_ns - stamp_ns > limits.max_stamp_behind_ns) {
    return "header.stamp_ns = " + s(stamp_ns) + " is " + s(now_ns - stamp_ns) + " behind the clock (" + s(now_ns) +
           "): from the far past";
  }
  return std::nullopt;
}

InputError check_odometry(const tabv_msgs_Odometry& m, const InputLimits& limits) {
  if (InputError e = check_vector("p_W", m.p_W, limits.max_position_m, "m")) return e;
  const double q[4] = {m.q_WB.w, m.q_WB.x, m.q_WB.y, m.q_WB.z};
  const char* names[4] = {"q_WB.w", "q_WB.x", "q_WB.y", "q_WB.z"};
  double n2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q[i])) return std::string(names[i]) + " = " + number(q[i]) + " is not finite";
    n2 += q[i] * q[i];
  }
  if (std::abs(std::sqrt(n2) - 1.0) > limits.max_quaternion_norm_error) {
    return "q_WB has norm " + number(std::sqrt(n2)) + ", not 1";
  }
  if (InputError e = check_vector("v_W", m.v_W, limits.max_speed_mps, "m/s")) return e;
  if (InputError e = check_vector("w_B", m.w_B, limits.max_angular_rate_radps, "rad/s")) return e;
  return check_mode(m.mode);
}

InputError check_imu(const tabv_msgs_Imu& m, const InputLimits& limits) {
  if (InputError e = check_vector("gyro_B", m.gyro_B, limits.max_angular_rate_radps, "rad/s")) return e;
  return check_vector("accel_B", m.accel_B, limits.max_accel_mps2, "m/s^2");
}

InputError check_control_command(const tabv_msgs_ControlCommand& m, const InputLimits& limits) {
  if (InputError e = check_value("thrust_N", m.thrust_N, limits.max_thrust_N, "N")) return e;
  if (m.thrust_N < 0.0) return "thrust_N = " + number(m.thrust_N) + " N is negative";
  if (InputError e = check_vector("torque_B", m.torque_B, limits.max_torque_Nm, "N m")) return e;
  if (InputError e = check_vector("alpha_B", m.alpha_B, limits.max_alpha_radps2, "rad/s^2")) return e;
  return check_mode(m.mode);
}

InputError check_rotor_thrust_command(const tabv_msgs_RotorThrustCommand& m, const InputLimits& limits) {
  for (int i = 0; i < 4; ++i) {
    if (InputError e =
            check_value("thrust_N[" + std::to_string(i) + "]", m.thrust_N[i], limits.max_rotor_thrust_N, "N")) {
      return e;
    }
  }
  return std::nullopt;
}

InputError check_rotor_speeds(const tabv_msgs_RotorSpeeds& m, const InputLimits& limits) {
  for (int i = 0; i < 4; ++i) {
    const std::string field = "speed_rpm[" + std::to_string(i) + "]";
    if (InputError e = check_value(field, m.speed_rpm[i], limits.max_rotor_speed_rpm, "rpm")) return e;
  }
  return std::nullopt;
}

InputError check_trajectory(const tabv_msgs_Trajectory& m, const InputLimits& limits) {
  if (m.pieces._length == 0 || m.pieces._buffer == nullptr) return std::string("pieces is empty");
  if (m.pieces._length > limits.max_trajectory_pieces) {
    return "pieces has " + std::to_string(m.pieces._length) + " pieces, more than " +
           std::to_string(limits.max_trajectory_pieces);
  }
  if (m.start_time_ns < 0)
    return "start_time_ns = " + number(static_cast<double>(m.start_time_ns) * 1e-9) + " s is negative";
  if (!std::isfinite(m.yaw_rad)) return "yaw_rad = " + number(m.yaw_rad) + " is not finite";
  for (uint32_t i = 0; i < m.pieces._length; ++i) {
    const tabv_msgs_TrajectoryPiece& p = m.pieces._buffer[i];
    const std::string at = "pieces[" + std::to_string(i) + "].";
    if (!std::isfinite(p.duration_s) || p.duration_s <= 0.0 || p.duration_s > limits.max_piece_duration_s) {
      return at + "duration_s = " + number(p.duration_s) + " s is not in (0, " + number(limits.max_piece_duration_s) +
             "] s";
    }
    for (int k = 0; k < 6; ++k) {
      const std::string field = at + "coeffs[" + std::to_string(k) + "]";
      if (InputError e = check_vector(field, p.coeffs[k], k == 0 ? limits.max_position_m : limits.max_coefficient,
                                      k == 0 ? "m" : "m/s^k")) {
        return e;
      }
    }
  }
  return std::nullopt;
}

InputError check_goal(const tabv_msgs_Goal& m, const InputLimits& limits) {
  if (InputError e = check_vector("p_W", m.p_W, limits.max_position_m, "m")) return e;
  if (m.has_heading && !std::isfinite(m.yaw_rad)) return "yaw_rad = " + number(m.yaw_rad) + " is not finite";
  if (!std::isfinite(m.tolerance_m) || m.tolerance_m <= 0.0 || m.tolerance_m > limits.max_tolerance_m) {
    return "tolerance_m = " + number(m.tolerance_m) + " m is not in (0, " + number(limits.max_tolerance_m) + "] m";
  }
  if (!m.allow_terrestrial && !m.allow_aerial) return std::string("allow_terrestrial and allow_aerial are both false");
  return std::nullopt;
}

}  // namespace tabv::model
