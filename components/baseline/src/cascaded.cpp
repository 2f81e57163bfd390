// Cascaded baseline controller (see cascaded.hpp for the equations and their sources).
#include "tabv/baseline/cascaded.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tabv::baseline {
namespace {

double YawOf(const Eigen::Quaterniond& q) {
  // Heading of x_B projected on the ground plane (ZYX yaw).
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

double WrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Exp map of a rotation vector.
Eigen::Quaterniond QuatExp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

bool Finite(const CascadedOdometry& o) {
  return std::isfinite(o.t_s) && o.p_W.allFinite() && o.q_WB.coeffs().allFinite() && o.v_W.allFinite() &&
         o.w_B.allFinite() && o.q_WB.norm() > 0.5;
}

bool Finite(const CascadedReference& r) {
  return r.p_W.allFinite() && r.v_W.allFinite() && r.a_W.allFinite() && std::isfinite(r.psi_rad) &&
         std::isfinite(r.psi_dot_radps) && r.w_B.allFinite();
}

model::Allocation MakeAllocation(const model::VehicleParams& vehicle, const CascadedParams& params) {
  std::string error;
  if (!vehicle.IsValid(&error)) throw std::invalid_argument("CascadedController: vehicle: " + error);
  if (!params.IsValid(&error)) throw std::invalid_argument("CascadedController: CascadedParams." + error);
  return model::Allocation(vehicle);
}

}  // namespace

CascadedReference ReferenceFromSample(const model::TrajectorySample& sample) {
  CascadedReference r;
  r.p_W = sample.ref.x.segment<3>(model::kPos);
  r.v_W = sample.ref.x.segment<3>(model::kVel);
  r.a_W = sample.flat.a_W;
  if (sample.mode == model::Mode::kTerrestrial) r.a_W.z() = 0.0;
  r.psi_rad = sample.ref.psi_rad;
  r.psi_dot_radps = sample.ref.psi_dot_radps;
  r.w_B = sample.ref.x.segment<3>(model::kOmega);
  r.mode = sample.mode;
  return r;
}

CascadedController::CascadedController(const model::VehicleParams& vehicle, const CascadedParams& params)
    : vehicle_(vehicle),
      params_(params),
      allocation_(MakeAllocation(vehicle, params)),
      inertia_(vehicle.inertia_diag_kgm2),
      dt_inner_s_(1.0 / params.inner_rate_hz),
      d_filter_(params.d_term_cutoff_hz, params.inner_rate_hz) {}

void CascadedController::reset() {
  active_ = false;
  mode_ = model::Mode::kTerrestrial;
  q_des_ = Eigen::Quaterniond::Identity();
  a_des_.setZero();
  w_ff_B_.setZero();
  psi_dot_ff_ = 0.0;
  thrust_z_N_ = 0.0;
  q_est_ = Eigen::Quaterniond::Identity();
  t_est_s_ = 0.0;
  have_gyro_ = false;
  t_gyro_s_ = 0.0;
  w_prev_filtered_.setZero();
  integral_.setZero();
  d_filter_.reset(Eigen::Vector3d::Zero());
}

void CascadedController::update_outer(const CascadedOdometry& o, const CascadedReference& ref) {
  if (!Finite(o) || !Finite(ref)) return;
  const double m = vehicle_.mass_kg;
  const double g = vehicle_.gravity_mps2;
  const double h_c = vehicle_.contact_height_m();

  // Hard mode switch (ground_judge).
  const double h_ref = ref.p_W.z() - h_c;
  const double h = o.p_W.z() - h_c;
  model::Mode mode = mode_;
  if (!active_) {
    mode = (o.on_ground && h_ref < params_.mode_switch_height_m) ? model::Mode::kTerrestrial : model::Mode::kAerial;
  } else if (mode_ == model::Mode::kTerrestrial) {
    if (h_ref >= params_.mode_switch_height_m) mode = model::Mode::kAerial;
  } else if (h_ref < params_.mode_switch_height_m && (o.on_ground || h < params_.mode_switch_height_m)) {
    mode = model::Mode::kTerrestrial;
  }
  if (active_ && mode != mode_) {
    ++mode_switches_;
    integral_.x() = 0.0;
    integral_.y() = 0.0;
  }
  mode_ = mode;

  // Position and velocity PD to a desired acceleration (px4ctrl).
  Eigen::Vector3d fb_xyz;
  fb_xyz.head<2>() =
      params_.kv_xy_per_s * (ref.v_W - o.v_W).head<2>() + params_.kp_xy_per_s2 * (ref.p_W - o.p_W).head<2>();
  fb_xyz.z() = params_.kv_z_per_s * (ref.v_W.z() - o.v_W.z()) + params_.kp_z_per_s2 * (ref.p_W.z() - o.p_W.z());
  const double fb_norm = fb_xyz.norm();
  if (fb_norm > params_.max_feedback_accel_mps2) fb_xyz *= params_.max_feedback_accel_mps2 / fb_norm;
  a_des_ = ref.a_W + fb_xyz;

  // Vertical thrust component; capped below m g on the ground so the wheels stay loaded.
  double thrust_z = m * (a_des_.z() + g);
  if (mode_ == model::Mode::kTerrestrial) thrust_z = std::min(thrust_z, params_.ground_vertical_thrust_ratio * m * g);
  thrust_z = std::max(thrust_z, 0.05 * m * g);
  thrust_z_N_ = thrust_z;
  const double g_eff = thrust_z / m;

  // Small-angle attitude in the current heading (px4ctrl).
  const double psi_now = YawOf(o.q_WB);
  const double c = std::cos(psi_now), s = std::sin(psi_now);
  double pitch = (a_des_.x() * c + a_des_.y() * s) / g_eff;
  double roll = (a_des_.x() * s - a_des_.y() * c) / g_eff;
  if (mode_ == model::Mode::kTerrestrial) roll = 0.0;
  const double tilt = std::sqrt(roll * roll + pitch * pitch);
  const double max_tilt = mode_ == model::Mode::kTerrestrial
                              ? std::min(params_.max_tilt_rad, params_.ground_max_tilt_rad)
                              : params_.max_tilt_rad;
  if (tilt > max_tilt) {
    roll *= max_tilt / tilt;
    pitch *= max_tilt / tilt;
  }
  // Yaw setpoint along the reference velocity (the reference heading); unwrap near the current yaw.
  const double psi_des = psi_now + WrapPi(ref.psi_rad - psi_now);
  q_des_ = Eigen::AngleAxisd(psi_des, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  psi_dot_ff_ = params_.yaw_rate_feedforward ? ref.psi_dot_radps : 0.0;
  w_ff_B_ = params_.body_rate_feedforward ? ref.w_B : Eigen::Vector3d::Zero();

  // Attitude estimate for the inner loop.
  q_est_ = o.q_WB.normalized();
  t_est_s_ = o.t_s;
  active_ = true;
}

void CascadedController::update_inner(const Eigen::Vector3d& gyro_B, double t_s, CascadedOutput* out) {
  out->mode = mode_;
  out->active = active_;
  const bool gyro_ok = gyro_B.allFinite() && std::isfinite(t_s);
  if (!active_ || !gyro_ok) {
    // Nothing to track yet (or a bad sample): rotors at the minimum on the ground, hold otherwise.
    if (!active_) {
      out->rotor_thrust_N.fill(vehicle_.rotor_thrust_min_N);
      out->wrench_demand.setZero();
      out->w_des_B.setZero();
    }
    return;
  }

  // Attitude estimate: odometry attitude propagated with the gyro.
  const double t_from = have_gyro_ ? std::max(t_gyro_s_, t_est_s_) : t_est_s_;
  const double dt_prop = t_s - t_from;
  if (dt_prop > 0.0 && dt_prop < 0.1) q_est_ = (q_est_ * QuatExp(gyro_B * dt_prop)).normalized();

  // Attitude loop: rate setpoint from the attitude error.
  Eigen::Quaterniond q_e = q_est_.conjugate() * q_des_;
  if (q_e.w() < 0.0) q_e.coeffs() = -q_e.coeffs();
  const Eigen::Vector3d e_att = 2.0 * q_e.vec();
  const Eigen::Matrix3d R = q_est_.toRotationMatrix();
  Eigen::Vector3d w_des(params_.attitude_p_roll_pitch_per_s * e_att.x(),
                        params_.attitude_p_roll_pitch_per_s * e_att.y(), params_.attitude_p_yaw_per_s * e_att.z());
  // Yaw-rate feed-forward about the world z axis, expressed in B.
  w_des += psi_dot_ff_ * R.transpose().col(2) + w_ff_B_;
  w_des.x() = std::clamp(w_des.x(), -params_.max_rate_roll_pitch_radps, params_.max_rate_roll_pitch_radps);
  w_des.y() = std::clamp(w_des.y(), -params_.max_rate_roll_pitch_radps, params_.max_rate_roll_pitch_radps);
  w_des.z() = std::clamp(w_des.z(), -params_.max_rate_yaw_radps, params_.max_rate_yaw_radps);

  // Rate loop: PID in angular acceleration.
  const Eigen::Vector3d w_f = d_filter_.step(gyro_B);
  if (!have_gyro_) w_prev_filtered_ = w_f;
  const Eigen::Vector3d w_dot_f = (w_f - w_prev_filtered_) / dt_inner_s_;
  w_prev_filtered_ = w_f;
  const Eigen::Vector3d e_w = w_des - gyro_B;
  const Eigen::Vector3d kp(params_.rate_p_roll_pitch_per_s, params_.rate_p_roll_pitch_per_s, params_.rate_p_yaw_per_s);
  const Eigen::Vector3d ki(params_.rate_i_roll_pitch_per_s2, params_.rate_i_roll_pitch_per_s2,
                           params_.rate_i_yaw_per_s2);
  const Eigen::Vector3d kd(params_.rate_d_roll_pitch, params_.rate_d_roll_pitch, 0.0);
  integral_ += ki.cwiseProduct(e_w) * dt_inner_s_;
  const double lim = params_.rate_integrator_limit_radps2;
  for (int i = 0; i < 3; ++i) integral_(i) = std::clamp(integral_(i), -lim, lim);
  if (mode_ == model::Mode::kTerrestrial) integral_.x() = 0.0;  // the wheels hold roll
  Eigen::Vector3d alpha = kp.cwiseProduct(e_w) + integral_ - kd.cwiseProduct(w_dot_f);
  if (mode_ == model::Mode::kTerrestrial) alpha.x() = kp.x() * e_w.x();
  const Eigen::Vector3d tau = inertia_.cwiseProduct(alpha) + gyro_B.cross(inertia_.cwiseProduct(gyro_B));

  // Collective thrust with tilt compensation.
  const double cos_tilt = std::max(R(2, 2), std::cos(params_.max_tilt_rad));
  const double thrust = thrust_z_N_ / cos_tilt;

  out->wrench_demand << thrust, tau;
  const Eigen::Vector4d t = allocation_.thrusts_from_wrench(out->wrench_demand, &out->allocation);
  for (int i = 0; i < 4; ++i) out->rotor_thrust_N[static_cast<size_t>(i)] = t(i);
  out->w_des_B = w_des;
  have_gyro_ = true;
  t_gyro_s_ = t_s;
}

}  // namespace tabv::baseline
