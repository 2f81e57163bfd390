#include "tabv/sim/sensors.hpp"

#include <cmath>
#include <limits>

namespace tabv::sim {

// ---- IMU -----------------------------------------------------------------------------------------

ImuNoiseModel::ImuNoiseModel(const ImuParams& p, double dt, std::uint64_t seed)
    : gyro_sigma_d_(p.gyro_noise_density_radps_per_sqrt_hz / std::sqrt(dt)),
      gyro_walk_d_(p.gyro_bias_random_walk_radps2_per_sqrt_hz * std::sqrt(dt)),
      accel_sigma_d_(p.accel_noise_density_mps2_per_sqrt_hz / std::sqrt(dt)),
      accel_walk_d_(p.accel_bias_random_walk_mps3_per_sqrt_hz * std::sqrt(dt)),
      rng_(seed) {
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = rng_.normal(p.gyro_turn_on_bias_sigma_radps);
  for (int i = 0; i < 3; ++i) accel_bias_[i] = rng_.normal(p.accel_turn_on_bias_sigma_mps2);
}

void ImuNoiseModel::sample(const Eigen::Vector3d& true_gyro_B, const Eigen::Vector3d& true_accel_B,
                           std::int64_t stamp_ns, ImuSample* out) {
  out->stamp_ns = stamp_ns;
  for (int i = 0; i < 3; ++i) {
    out->gyro_B[i] = true_gyro_B[i] + gyro_bias_[i] + rng_.normal(gyro_sigma_d_);
    out->accel_B[i] = true_accel_B[i] + accel_bias_[i] + rng_.normal(accel_sigma_d_);
  }
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] += rng_.normal(gyro_walk_d_);
    accel_bias_[i] += rng_.normal(accel_walk_d_);
  }
}

// ---- depth camera --------------------------------------------------------------------------------

DepthCamera::DepthCamera(const DepthCameraParams& p, std::uint64_t seed)
    : params_(p),
      R_BC_(optical_rotation_BC(p.tilt_down_rad)),
      pinhole_(PinholeModel::from_fov(p.width_px, p.height_px, p.horizontal_fov_rad, p.vertical_fov_rad)),
      rng_(seed) {
  const int w = p.width_px;
  const int h = p.height_px;
  rays_C_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  range_per_depth_.resize(rays_C_.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = pinhole_.ray_C(u, v);
      const std::size_t k = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
      range_per_depth_[k] = d.norm();
      rays_C_[k] = d / range_per_depth_[k];
    }
  }
}

void DepthCamera::prepare(DepthFrame* frame) const {
  frame->width = params_.width_px;
  frame->height = params_.height_px;
  frame->xyz.resize(3 * rays_C_.size());
}

void DepthCamera::render(const World& world, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                         std::int64_t stamp_ns, DepthFrame* frame) {
  if (frame->xyz.size() != 3 * rays_C_.size()) prepare(frame);
  const Eigen::Matrix3d R_WB = q_WB.toRotationMatrix();
  const Eigen::Matrix3d R_WC = R_WB * R_BC_;
  const Eigen::Vector3d p_WC = p_WB + R_WB * params_.position_B_m;
  frame->stamp_ns = stamp_ns;
  frame->world_frame = params_.points_in_world_frame;
  frame->p_WC = p_WC;
  frame->q_WC = Eigen::Quaterniond(R_WC);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  int valid = 0;
  int no_return = 0;
  float* out = frame->xyz.data();
  for (std::size_t k = 0; k < rays_C_.size(); ++k, out += 3) {
    const Eigen::Vector3d d_W = R_WC * rays_C_[k];
    const double max_range = params_.max_depth_m * range_per_depth_[k];
    const RayHit hit = world.cast_ray(p_WC, d_W, max_range, params_.see_ground);
    if (!hit.hit) {
      // Nothing within max_depth_m: the ray is known free that far (the mapping clears it).
      out[0] = out[1] = out[2] = inf;
      ++no_return;
      continue;
    }
    double depth = hit.distance_m / range_per_depth_[k];
    if (params_.depth_noise_coeff_per_m > 0.0) depth += rng_.normal(params_.depth_noise_coeff_per_m * depth * depth);
    if (depth < params_.min_depth_m || depth > params_.max_depth_m) {
      // Something is there but out of the measurable depths (too near, or noise beyond the far
      // limit): no measurement, which says nothing about free space.
      out[0] = out[1] = out[2] = nan;
      continue;
    }
    const double range = depth * range_per_depth_[k];
    const Eigen::Vector3d p =
        params_.points_in_world_frame ? Eigen::Vector3d(p_WC + range * d_W) : Eigen::Vector3d(range * rays_C_[k]);
    out[0] = static_cast<float>(p.x());
    out[1] = static_cast<float>(p.y());
    out[2] = static_cast<float>(p.z());
    ++valid;
  }
  frame->valid_points = valid;
  frame->no_return_points = no_return;
}

}  // namespace tabv::sim
