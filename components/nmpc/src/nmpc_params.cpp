#include "tabv/nmpc/nmpc_params.hpp"

#include <cmath>
#include <string>

namespace tabv {
namespace nmpc {
namespace {

bool Fail(std::string* error, const char* field, const char* reason) {
  if (error != nullptr) *error = std::string("NmpcParams.") + field + ": " + reason;
  return false;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

template <typename Vector>
bool NonNegativeVector(const Vector& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

}  // namespace

bool NmpcParams::IsValid(std::string* error) const {
  if (horizon_steps < 1 || horizon_steps > 200) return Fail(error, "horizon_steps", "must be in [1, 200]");
  if (!Positive(step_s) || step_s > 1.0) return Fail(error, "step_s", "must be in (0, 1] s");
  if (!Positive(control_rate_hz) || control_rate_hz > 10000.0) {
    return Fail(error, "control_rate_hz", "must be in (0, 10000] Hz");
  }
  if (!NonNegativeVector(weight_position)) return Fail(error, "weight_position", "must be finite and >= 0");
  if (!NonNegativeVector(weight_attitude)) return Fail(error, "weight_attitude", "must be finite and >= 0");
  if (!NonNegativeVector(weight_velocity)) return Fail(error, "weight_velocity", "must be finite and >= 0");
  if (!NonNegativeVector(weight_angular_velocity)) {
    return Fail(error, "weight_angular_velocity", "must be finite and >= 0");
  }
  // The input weights make the QP Hessian positive definite: they must be strictly positive.
  if (!Positive(weight_thrust)) return Fail(error, "weight_thrust", "must be finite and > 0");
  if (!Positive(weight_torque_xy)) return Fail(error, "weight_torque_xy", "must be finite and > 0");
  if (!Positive(weight_torque_z)) return Fail(error, "weight_torque_z", "must be finite and > 0");
  if (!NonNegative(terminal_weight_scale)) return Fail(error, "terminal_weight_scale", "must be finite and >= 0");
  if (!Positive(max_position_error_m)) return Fail(error, "max_position_error_m", "must be > 0");
  if (!NonNegative(min_normal_force_N)) return Fail(error, "min_normal_force_N", "must be finite and >= 0");
  if (max_qp_iterations < 1) return Fail(error, "max_qp_iterations", "must be >= 1");
  if (!NonNegative(prepare_time_tolerance_s)) return Fail(error, "prepare_time_tolerance_s", "must be >= 0");
  if (!Positive(max_shift_s)) return Fail(error, "max_shift_s", "must be > 0");
  if (!Positive(stale_state_timeout_s)) return Fail(error, "stale_state_timeout_s", "must be > 0");
  if (!Positive(max_cost)) return Fail(error, "max_cost", "must be > 0");
  if (!NonNegative(fallback_max_age_s)) return Fail(error, "fallback_max_age_s", "must be >= 0");
  if (!NonNegative(safe_attitude_gain_radps2)) return Fail(error, "safe_attitude_gain_radps2", "must be >= 0");
  if (!NonNegative(safe_rate_gain_radps)) return Fail(error, "safe_rate_gain_radps", "must be >= 0");
  return true;
}

}  // namespace nmpc
}  // namespace tabv
