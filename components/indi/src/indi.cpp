// INDI inner loop, paper Sec. V-B eqs. 34-37, with the allocation of eq. 3 (see indi.hpp).
#include "tabv/indi/indi.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tabv::indi {
namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

const IndiParams& CheckedParams(const IndiParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument("Indi: invalid IndiParams: " + error);
  return params;
}

const model::VehicleParams& CheckedVehicle(const model::VehicleParams& vehicle) {
  std::string error;
  if (!vehicle.IsValid(&error)) throw std::invalid_argument("Indi: invalid VehicleParams: " + error);
  return vehicle;
}

}  // namespace

const char* ToString(IndiState state) {
  switch (state) {
    case IndiState::kIndi:
      return "indi";
    case IndiState::kPassThrough:
      return "pass_through";
    case IndiState::kSensorFallback:
      return "sensor_fallback";
    case IndiState::kSafeCommand:
      return "safe_command";
  }
  return "unknown";
}

const char* ToString(CommandCheck check) {
  switch (check) {
    case CommandCheck::kAccepted:
      return "accepted";
    case CommandCheck::kRejectedNonFinite:
      return "rejected: non-finite field";
    case CommandCheck::kRejectedTime:
      return "rejected: non-finite receive time";
  }
  return "unknown";
}

Indi::Indi(const model::VehicleParams& vehicle, const IndiParams& params)
    : vehicle_(CheckedVehicle(vehicle)),
      params_(CheckedParams(params)),
      allocation_(vehicle_),
      inertia_(vehicle_.inertia_diag_kgm2),
      period_s_(1.0 / params_.rate_hz),
      gyro_filter_(params_.cutoff_hz, params_.rate_hz),
      torque_filter_(params_.cutoff_hz, params_.rate_hz) {
  reset();
}

void Indi::reset() {
  gyro_started_ = false;
  torque_started_ = false;
  have_command_ = false;
  last_mode_ = model::Mode::kTerrestrial;
  bound_started_ = false;
  w_hat_prev_.setZero();
  last_output_.fill(vehicle_.rotor_thrust_min_N);
}

CommandCheck Indi::set_command(const IndiCommand& command, double t_s) {
  if (!std::isfinite(t_s)) {
    ++totals_.commands_rejected;
    return CommandCheck::kRejectedTime;
  }
  if (!std::isfinite(command.thrust_N) || !AllFinite(command.torque_B_Nm) || !AllFinite(command.alpha_B_radps2)) {
    ++totals_.commands_rejected;
    return CommandCheck::kRejectedNonFinite;
  }
  command_ = command;
  command_t_s_ = t_s;
  have_command_ = true;
  last_mode_ = command.mode;
  return CommandCheck::kAccepted;
}

Eigen::Vector3d Indi::target_bound(model::Mode mode) const {
  if (mode == model::Mode::kTerrestrial) {
    return {params_.terrestrial_max_compensation_roll_Nm, params_.terrestrial_max_compensation_pitch_Nm,
            params_.terrestrial_max_compensation_yaw_Nm};
  }
  return {params_.aerial_max_compensation_roll_Nm, params_.aerial_max_compensation_pitch_Nm,
          params_.aerial_max_compensation_yaw_Nm};
}

void Indi::update(const IndiMeasurement& m, IndiOutput* out) {
  IndiStatus& st = out->status;
  st = totals_;
  ++st.updates;
  const double t = m.t_s;
  const bool time_ok = std::isfinite(t);
  const double timeout = params_.sensor_timeout_s;

  // 1. Gyro: a good sample enters the filter; a bad one is replaced by the last good input so the
  //    gyro and torque filters keep stepping together.
  const bool gyro_good =
      time_ok && AllFinite(m.gyro_B_radps) && m.gyro_B_radps.cwiseAbs().maxCoeff() <= params_.gyro_max_radps;
  if (gyro_good) {
    const bool restart = !gyro_started_ || !(std::abs(t - last_gyro_t_s_) <= timeout);
    last_gyro_ = m.gyro_B_radps;
    last_gyro_t_s_ = t;
    if (restart) {
      gyro_filter_.reset(last_gyro_);
      w_hat_prev_ = last_gyro_;
      gyro_started_ = true;
    } else {
      w_hat_prev_ = gyro_filter_.output();
      gyro_filter_.step(last_gyro_);
    }
  } else {
    ++st.gyro_rejected;
    if (gyro_started_) {
      w_hat_prev_ = gyro_filter_.output();
      gyro_filter_.step(last_gyro_);
    }
  }
  st.gyro_accepted = gyro_good;
  st.gyro_fresh = gyro_started_ && time_ok && std::abs(t - last_gyro_t_s_) <= timeout;

  // 2. Rotor torque from the measured speeds: t_i = c_t rpm_i^2, tau_m = rows 1..3 of M t (eq. 3).
  bool speeds_plausible = true;
  for (double rpm : m.rotor_speed_rpm) {
    speeds_plausible = speeds_plausible && std::isfinite(rpm) && std::abs(rpm) <= params_.rotor_speed_max_rpm;
  }
  const double rpm_age_s = t - m.rotor_speed_stamp_s;
  const bool rpm_recent = time_ok && std::isfinite(m.rotor_speed_stamp_s) && std::abs(rpm_age_s) <= timeout;
  const bool rpm_good = speeds_plausible && rpm_recent;
  if (!speeds_plausible && std::isfinite(m.rotor_speed_stamp_s)) ++st.rotor_speed_rejected;
  if (rpm_good) {
    Eigen::Vector4d thrusts;
    for (int i = 0; i < 4; ++i) {
      thrusts[i] = vehicle_.rotor_thrust_from_speed_N(m.rotor_speed_rpm[static_cast<std::size_t>(i)]);
    }
    const bool restart = !torque_started_ || !(std::abs(t - last_torque_t_s_) <= timeout);
    last_torque_ = allocation_.wrench_from_thrusts(thrusts).tail<3>();
    last_torque_t_s_ = m.rotor_speed_stamp_s;
    if (restart) {
      torque_filter_.reset(last_torque_);
      torque_started_ = true;
    } else {
      torque_filter_.step(last_torque_);
    }
  } else if (torque_started_) {
    torque_filter_.step(last_torque_);
  }
  st.rotor_speed_accepted = rpm_good;
  st.rotor_speed_fresh = torque_started_ && time_ok && std::abs(t - last_torque_t_s_) <= timeout;

  // 3. Filtered quantities and the external-torque estimate of eq. 34.
  const Eigen::Vector3d& w_hat = gyro_filter_.output();
  st.w_hat_B_radps = gyro_started_ ? w_hat : Eigen::Vector3d::Zero();
  st.alpha_hat_B_radps2 = gyro_started_ ? Eigen::Vector3d((w_hat - w_hat_prev_) / period_s_) : Eigen::Vector3d::Zero();
  st.tau_hat_B_Nm = torque_started_ ? torque_filter_.output() : Eigen::Vector3d::Zero();
  const Eigen::Vector3d Jw = inertia_.cwiseProduct(st.w_hat_B_radps);
  st.tau_ext_B_Nm = inertia_.cwiseProduct(st.alpha_hat_B_radps2) - st.tau_hat_B_Nm + st.w_hat_B_radps.cross(Jw);
  const bool sensors_ok = st.gyro_fresh && st.rotor_speed_fresh;

  // 4. The command in force, or the safe command.
  st.command_age_s = have_command_ && time_ok ? t - command_t_s_ : std::numeric_limits<double>::infinity();
  st.command_fresh = have_command_ && std::abs(st.command_age_s) <= params_.stale_command_timeout_s;
  double thrust_N = 0.0;
  Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_des = Eigen::Vector3d::Zero();
  model::Mode mode = last_mode_;
  if (st.command_fresh) {
    thrust_N = command_.thrust_N;
    tau_B = command_.torque_B_Nm;
    alpha_des = command_.alpha_B_radps2;
    mode = command_.mode;
  } else if (mode == model::Mode::kAerial) {
    thrust_N = params_.fallback_thrust_ratio * vehicle_.hover_thrust_N();
    if (st.gyro_fresh) {
      alpha_des = -params_.fallback_rate_damping_per_s * st.w_hat_B_radps;
      tau_B = inertia_.cwiseProduct(alpha_des) + st.w_hat_B_radps.cross(Jw);  // eq. 36 inverted
    }
  }  // terrestrial (or never commanded): T = 0, tau = 0, the rotors stop
  st.mode = mode;

  // Compensation bounds follow the mode at a limited rate.
  const Eigen::Vector3d target = target_bound(mode);
  if (!bound_started_) {
    bound_ = target;
    bound_started_ = true;
  } else {
    const double step = params_.compensation_bound_rate_Nm_per_s * period_s_;
    bound_ += (target - bound_).cwiseMax(-step).cwiseMin(step);
  }
  st.compensation_bound_B_Nm = bound_;

  // 5. Torque demand: eq. 37 with the bounded compensation, or pass-through.
  Eigen::Vector3d tau_d = tau_B;
  if (params_.enabled && sensors_ok) {
    const Eigen::Vector3d tau_indi = st.tau_hat_B_Nm + inertia_.cwiseProduct(alpha_des - st.alpha_hat_B_radps2);
    const Eigen::Vector3d compensation = tau_indi - tau_B;
    for (int i = 0; i < 3; ++i) {
      const double c = std::clamp(compensation[i], -bound_[i], bound_[i]);
      st.compensation_limited[static_cast<std::size_t>(i)] = c != compensation[i];
      tau_d[i] = tau_B[i] + c;
    }
  }
  if (!st.command_fresh) {
    st.state = IndiState::kSafeCommand;
    ++st.safe_command_updates;
  } else if (!params_.enabled) {
    st.state = IndiState::kPassThrough;
  } else if (!sensors_ok) {
    st.state = IndiState::kSensorFallback;
  } else {
    st.state = IndiState::kIndi;
  }

  // 6. Allocation with the model's saturation policy (eq. 3 inverted).
  st.wrench_demand << thrust_N, tau_d;
  allocation_.thrusts_from_wrench(st.wrench_demand, &st.allocation);
  if (st.allocation.thrusts_N.allFinite()) {
    for (int i = 0; i < 4; ++i) last_output_[static_cast<std::size_t>(i)] = st.allocation.thrusts_N[i];
  }  // else (cannot happen: every input above is finite) the last good output is repeated
  out->rotor_thrust_N = last_output_;

  // Message: the most important condition.
  if (!st.allocation.thrusts_N.allFinite()) {
    st.message = "internal error: non-finite allocation, previous rotor command repeated";
  } else if (!st.command_fresh) {
    st.message = have_command_ ? "control command stale: safe command" : "no control command yet: safe command";
  } else if (params_.enabled && !st.gyro_fresh) {
    st.message = "gyro missing or stale: INDI off, command torque passed through";
  } else if (params_.enabled && !st.rotor_speed_fresh) {
    st.message = "rotor speeds missing or stale: INDI off, command torque passed through";
  } else if (!st.gyro_accepted) {
    st.message = "gyro sample rejected (non-finite or implausible): previous sample held";
  } else if (!st.rotor_speed_accepted) {
    st.message = "rotor speeds rejected (non-finite or implausible): previous sample held";
  } else if (st.compensation_limited[0] || st.compensation_limited[1] || st.compensation_limited[2]) {
    st.message = "INDI compensation at its bound";
  } else if (st.allocation.saturated) {
    st.message = "rotor allocation saturated";
  } else {
    st.message = "";
  }

  // Carry the totals to the next update.
  totals_.updates = st.updates;
  totals_.gyro_rejected = st.gyro_rejected;
  totals_.rotor_speed_rejected = st.rotor_speed_rejected;
  totals_.safe_command_updates = st.safe_command_updates;
}

}  // namespace tabv::indi
