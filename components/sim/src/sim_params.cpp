#include "tabv/sim/sim_params.hpp"

#include <cmath>
#include <sstream>

#include "yaml_util.hpp"

namespace tabv::sim {
namespace {

// Writes "<field>: <reason>" and returns false, so checks read as `ok = ok && check(...)`.
bool fail(std::string* error, const std::string& field, const std::string& reason) {
  if (error != nullptr) *error = field + ": " + reason;
  return false;
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

const char* to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::kLeapfrog:
      return "leapfrog";
    case Integrator::kEuler:
      return "euler";
    case Integrator::kRk4:
      return "rk4";
  }
  return "?";
}

bool SimParams::IsValid(std::string* error) const {
  if (!positive(timestep_s) || timestep_s > 1e-3) {
    return fail(error, "timestep_s", "must be in (0, 0.001] s");
  }
  const double ns = timestep_s * 1e9;
  if (std::abs(ns - std::round(ns)) > 1e-6) {
    return fail(error, "timestep_s", "must be a whole number of nanoseconds");
  }
  if (!positive(contact_time_constant_s) || contact_time_constant_s < 2.0 * timestep_s) {
    return fail(error, "contact_time_constant_s", "must be >= 2 * timestep_s (MuJoCo solref)");
  }
  if (!positive(contact_damping_ratio)) return fail(error, "contact_damping_ratio", "must be > 0");
  if (!non_negative(body_friction_coeff)) return fail(error, "body_friction_coeff", "must be >= 0");
  if (!positive(rolling_speed_epsilon_mps)) {
    return fail(error, "rolling_speed_epsilon_mps", "must be > 0");
  }
  if (!positive(wheel_mass_kg)) return fail(error, "wheel_mass_kg", "must be > 0");
  if (!positive(rotor_radius_m)) return fail(error, "rotor_radius_m", "must be > 0");
  if (!finite3(frame_half_size_m) || frame_half_size_m.minCoeff() <= 0.0) {
    return fail(error, "frame_half_size_m", "must be > 0 on every axis");
  }
  if (!positive(obstacle_proxy_radius_m)) {
    return fail(error, "obstacle_proxy_radius_m", "must be > 0");
  }
  if (!non_negative(ground_contact_force_threshold_N)) {
    return fail(error, "ground_contact_force_threshold_N", "must be >= 0");
  }
  if (!positive(mismatch.mass_scale)) return fail(error, "mismatch.mass_scale", "must be > 0");
  if (!finite3(mismatch.inertia_scale) || mismatch.inertia_scale.minCoeff() <= 0.0) {
    return fail(error, "mismatch.inertia_scale", "must be > 0 on every axis");
  }
  if (!finite3(mismatch.com_offset_B_m)) {
    return fail(error, "mismatch.com_offset_B_m", "must be finite");
  }
  const double max_rate = 1.0 / timestep_s + 1e-6;
  auto rate_ok = [&](double r) { return positive(r) && r <= max_rate; };
  if (!rate_ok(imu.rate_hz)) return fail(error, "imu.rate_hz", "must be in (0, 1 / timestep_s]");
  for (const auto& [name, v] :
       {std::make_pair("imu.gyro_noise_density_radps_per_sqrt_hz", imu.gyro_noise_density_radps_per_sqrt_hz),
        std::make_pair("imu.gyro_bias_random_walk_radps2_per_sqrt_hz", imu.gyro_bias_random_walk_radps2_per_sqrt_hz),
        std::make_pair("imu.gyro_turn_on_bias_sigma_radps", imu.gyro_turn_on_bias_sigma_radps),
        std::make_pair("imu.accel_noise_density_mps2_per_sqrt_hz", imu.accel_noise_density_mps2_per_sqrt_hz),
        std::make_pair("imu.accel_bias_random_walk_mps3_per_sqrt_hz", imu.accel_bias_random_walk_mps3_per_sqrt_hz),
        std::make_pair("imu.accel_turn_on_bias_sigma_mps2", imu.accel_turn_on_bias_sigma_mps2),
        std::make_pair("odometry.position_noise_sigma_m", odometry.position_noise_sigma_m),
        std::make_pair("odometry.velocity_noise_sigma_mps", odometry.velocity_noise_sigma_mps),
        std::make_pair("odometry.attitude_noise_sigma_rad", odometry.attitude_noise_sigma_rad),
        std::make_pair("odometry.angular_velocity_noise_sigma_radps", odometry.angular_velocity_noise_sigma_radps),
        std::make_pair("rotor_speed.noise_sigma_rpm", rotor_speed.noise_sigma_rpm),
        std::make_pair("depth.depth_noise_coeff_per_m", depth.depth_noise_coeff_per_m)}) {
    if (!non_negative(v)) return fail(error, name, "must be >= 0");
  }
  if (!finite3(imu.position_B_m)) return fail(error, "imu.position_B_m", "must be finite");
  if (!rate_ok(odometry.rate_hz)) return fail(error, "odometry.rate_hz", "must be in (0, 1 / timestep_s]");
  if (!rate_ok(rotor_speed.rate_hz)) {
    return fail(error, "rotor_speed.rate_hz", "must be in (0, 1 / timestep_s]");
  }
  if (!rate_ok(depth.rate_hz)) return fail(error, "depth.rate_hz", "must be in (0, 1 / timestep_s]");
  if (depth.width_px < 1 || depth.width_px > 4096) return fail(error, "depth.width_px", "must be in [1, 4096]");
  if (depth.height_px < 1 || depth.height_px > 4096) return fail(error, "depth.height_px", "must be in [1, 4096]");
  if (!positive(depth.horizontal_fov_rad) || depth.horizontal_fov_rad >= 3.1) {
    return fail(error, "depth.horizontal_fov_rad", "must be in (0, 3.1) rad");
  }
  if (!positive(depth.vertical_fov_rad) || depth.vertical_fov_rad >= 3.1) {
    return fail(error, "depth.vertical_fov_rad", "must be in (0, 3.1) rad");
  }
  if (!non_negative(depth.min_depth_m)) return fail(error, "depth.min_depth_m", "must be >= 0");
  if (!positive(depth.max_depth_m) || depth.max_depth_m <= depth.min_depth_m) {
    return fail(error, "depth.max_depth_m", "must be > depth.min_depth_m");
  }
  if (!finite3(depth.position_B_m)) return fail(error, "depth.position_B_m", "must be finite");
  if (!std::isfinite(depth.tilt_down_rad) || std::abs(depth.tilt_down_rad) > 1.6) {
    return fail(error, "depth.tilt_down_rad", "must be in [-1.6, 1.6] rad");
  }
  return true;
}

SimParams sim_params_from_yaml(const YAML::Node& node, const std::string& source_name) {
  const detail::YamlContext ctx(source_name);
  SimParams p;
  if (!node || node.IsNull()) return p;
  ctx.check_keys(
      node, "",
      {"timestep_s", "integrator", "contact_time_constant_s", "contact_damping_ratio", "body_friction_coeff",
       "rolling_speed_epsilon_mps", "wheel_mass_kg", "rotor_radius_m", "frame_half_size_m", "obstacle_proxy_radius_m",
       "ground_contact_force_threshold_N", "mismatch", "imu", "odometry", "rotor_speed", "depth"});
  auto num = [&](const YAML::Node& map, const std::string& prefix, const char* key, double* out) {
    if (map[key]) *out = ctx.as_double(map[key], detail::YamlContext::join(prefix, key));
  };
  auto vec3 = [&](const YAML::Node& map, const std::string& prefix, const char* key, Eigen::Vector3d* out) {
    if (map[key]) *out = ctx.as_vector<3>(map[key], detail::YamlContext::join(prefix, key));
  };
  auto flag = [&](const YAML::Node& map, const std::string& prefix, const char* key, bool* out) {
    if (map[key]) *out = ctx.as_bool(map[key], detail::YamlContext::join(prefix, key));
  };
  num(node, "", "timestep_s", &p.timestep_s);
  if (node["integrator"]) {
    const std::string s = ctx.as_string(node["integrator"], "integrator");
    if (s == "leapfrog") {
      p.integrator = Integrator::kLeapfrog;
    } else if (s == "euler") {
      p.integrator = Integrator::kEuler;
    } else if (s == "rk4") {
      p.integrator = Integrator::kRk4;
    } else {
      ctx.fail(node["integrator"], "integrator", "must be leapfrog, euler or rk4, got '" + s + "'");
    }
  }
  num(node, "", "contact_time_constant_s", &p.contact_time_constant_s);
  num(node, "", "contact_damping_ratio", &p.contact_damping_ratio);
  num(node, "", "body_friction_coeff", &p.body_friction_coeff);
  num(node, "", "rolling_speed_epsilon_mps", &p.rolling_speed_epsilon_mps);
  num(node, "", "wheel_mass_kg", &p.wheel_mass_kg);
  num(node, "", "rotor_radius_m", &p.rotor_radius_m);
  vec3(node, "", "frame_half_size_m", &p.frame_half_size_m);
  num(node, "", "obstacle_proxy_radius_m", &p.obstacle_proxy_radius_m);
  num(node, "", "ground_contact_force_threshold_N", &p.ground_contact_force_threshold_N);
  if (const YAML::Node n = node["mismatch"]) {
    ctx.check_keys(n, "mismatch", {"mass_scale", "inertia_scale", "com_offset_B_m"});
    num(n, "mismatch", "mass_scale", &p.mismatch.mass_scale);
    vec3(n, "mismatch", "inertia_scale", &p.mismatch.inertia_scale);
    vec3(n, "mismatch", "com_offset_B_m", &p.mismatch.com_offset_B_m);
  }
  if (const YAML::Node n = node["imu"]) {
    ctx.check_keys(
        n, "imu",
        {"enabled", "rate_hz", "gyro_noise_density_radps_per_sqrt_hz", "gyro_bias_random_walk_radps2_per_sqrt_hz",
         "gyro_turn_on_bias_sigma_radps", "accel_noise_density_mps2_per_sqrt_hz",
         "accel_bias_random_walk_mps3_per_sqrt_hz", "accel_turn_on_bias_sigma_mps2", "position_B_m"});
    flag(n, "imu", "enabled", &p.imu.enabled);
    num(n, "imu", "rate_hz", &p.imu.rate_hz);
    num(n, "imu", "gyro_noise_density_radps_per_sqrt_hz", &p.imu.gyro_noise_density_radps_per_sqrt_hz);
    num(n, "imu", "gyro_bias_random_walk_radps2_per_sqrt_hz", &p.imu.gyro_bias_random_walk_radps2_per_sqrt_hz);
    num(n, "imu", "gyro_turn_on_bias_sigma_radps", &p.imu.gyro_turn_on_bias_sigma_radps);
    num(n, "imu", "accel_noise_density_mps2_per_sqrt_hz", &p.imu.accel_noise_density_mps2_per_sqrt_hz);
    num(n, "imu", "accel_bias_random_walk_mps3_per_sqrt_hz", &p.imu.accel_bias_random_walk_mps3_per_sqrt_hz);
    num(n, "imu", "accel_turn_on_bias_sigma_mps2", &p.imu.accel_turn_on_bias_sigma_mps2);
    vec3(n, "imu", "position_B_m", &p.imu.position_B_m);
  }
  if (const YAML::Node n = node["odometry"]) {
    ctx.check_keys(n, "odometry",
                   {"enabled", "rate_hz", "position_noise_sigma_m", "velocity_noise_sigma_mps",
                    "attitude_noise_sigma_rad", "angular_velocity_noise_sigma_radps"});
    flag(n, "odometry", "enabled", &p.odometry.enabled);
    num(n, "odometry", "rate_hz", &p.odometry.rate_hz);
    num(n, "odometry", "position_noise_sigma_m", &p.odometry.position_noise_sigma_m);
    num(n, "odometry", "velocity_noise_sigma_mps", &p.odometry.velocity_noise_sigma_mps);
    num(n, "odometry", "attitude_noise_sigma_rad", &p.odometry.attitude_noise_sigma_rad);
    num(n, "odometry", "angular_velocity_noise_sigma_radps", &p.odometry.angular_velocity_noise_sigma_radps);
  }
  if (const YAML::Node n = node["rotor_speed"]) {
    ctx.check_keys(n, "rotor_speed", {"enabled", "rate_hz", "noise_sigma_rpm"});
    flag(n, "rotor_speed", "enabled", &p.rotor_speed.enabled);
    num(n, "rotor_speed", "rate_hz", &p.rotor_speed.rate_hz);
    num(n, "rotor_speed", "noise_sigma_rpm", &p.rotor_speed.noise_sigma_rpm);
  }
  if (const YAML::Node n = node["depth"]) {
    ctx.check_keys(n, "depth",
                   {"enabled", "rate_hz", "width_px", "height_px", "horizontal_fov_rad", "vertical_fov_rad",
                    "min_depth_m", "max_depth_m", "depth_noise_coeff_per_m", "position_B_m", "tilt_down_rad",
                    "points_in_world_frame", "see_ground"});
    flag(n, "depth", "enabled", &p.depth.enabled);
    num(n, "depth", "rate_hz", &p.depth.rate_hz);
    if (n["width_px"]) p.depth.width_px = static_cast<int>(ctx.as_int(n["width_px"], "depth.width_px"));
    if (n["height_px"]) p.depth.height_px = static_cast<int>(ctx.as_int(n["height_px"], "depth.height_px"));
    num(n, "depth", "horizontal_fov_rad", &p.depth.horizontal_fov_rad);
    num(n, "depth", "vertical_fov_rad", &p.depth.vertical_fov_rad);
    num(n, "depth", "min_depth_m", &p.depth.min_depth_m);
    num(n, "depth", "max_depth_m", &p.depth.max_depth_m);
    num(n, "depth", "depth_noise_coeff_per_m", &p.depth.depth_noise_coeff_per_m);
    vec3(n, "depth", "position_B_m", &p.depth.position_B_m);
    num(n, "depth", "tilt_down_rad", &p.depth.tilt_down_rad);
    flag(n, "depth", "points_in_world_frame", &p.depth.points_in_world_frame);
    flag(n, "depth", "see_ground", &p.depth.see_ground);
  }
  std::string error;
  if (!p.IsValid(&error)) {
    // Point at the offending key's line when it is in the node.
    const std::string field = error.substr(0, error.find(':'));
    const std::size_t dot = field.find('.');
    // (YAML::Node assignment writes through the reference, so pick the node in one expression.)
    const YAML::Node at = [&]() -> YAML::Node {
      if (dot == std::string::npos) return node[field] ? node[field] : node;
      const YAML::Node group = node[field.substr(0, dot)];
      return group && group[field.substr(dot + 1)] ? group[field.substr(dot + 1)] : node;
    }();
    ctx.fail(at, field, error.substr(error.find(':') + 2));
  }
  return p;
}

}  // namespace tabv::sim
