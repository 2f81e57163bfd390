#include "tabv/sim/sim_params.hpp"

#include <cmath>
#include <sstream>

#include "tabv/config/config.hpp"

namespace tabv::sim {
namespace {

// Writes "<field>: <reason>" and returns false, so checks read as `ok = ok && check(...)`.
bool fail(std::string* error, const std::string& field, const std::string& reason) {
  if (error != nullptr) *error = field + ": " + reason;
  return false;
}

}  // namespace

const char* to_string(Integrator integrator) { return config::detail::enum_name(integrator); }
const char* to_string(PlantProfile plant) { return config::detail::enum_name(plant); }

std::optional<PlantProfile> plant_from_name(const std::string& name) {
  for (const auto& [value, value_name] : config::EnumNames<PlantProfile>::kValues) {
    if (name == value_name) return value;
  }
  return std::nullopt;
}

bool ParameterErrorParams::check_consistency(std::string* error) const {
  if (com_offset_max_m < com_offset_min_m) return fail(error, "com_offset_max_m", "must be >= com_offset_min_m");
  return true;
}

bool SimParams::check_consistency(std::string* error) const {
  const double ns = timestep_s * 1e9;
  if (std::abs(ns - std::round(ns)) > 1e-6) {
    return fail(error, "timestep_s", "must be a whole number of nanoseconds");
  }
  if (contact_time_constant_s < 2.0 * timestep_s) {
    return fail(error, "contact_time_constant_s", "must be >= 2 * timestep_s (MuJoCo solref)");
  }
  const double max_rate = 1.0 / timestep_s + 1e-6;
  if (imu.rate_hz > max_rate) return fail(error, "imu.rate_hz", "must be in (0, 1 / timestep_s]");
  if (odometry.rate_hz > max_rate) return fail(error, "odometry.rate_hz", "must be in (0, 1 / timestep_s]");
  if (rotor_speed.rate_hz > max_rate) return fail(error, "rotor_speed.rate_hz", "must be in (0, 1 / timestep_s]");
  if (depth.rate_hz > max_rate) return fail(error, "depth.rate_hz", "must be in (0, 1 / timestep_s]");
  if (depth.max_depth_m <= depth.min_depth_m) return fail(error, "depth.max_depth_m", "must be > depth.min_depth_m");
  // The delay lines hold whole steps (checked also with the ideal plant, so that a file is valid or
  // not whatever its profile).
  const auto whole_steps = [&](double seconds) {
    const double steps = seconds / timestep_s;
    return std::abs(steps - std::round(steps)) <= 1e-6;
  };
  if (!whole_steps(realistic.latency.odometry_s)) {
    return fail(error, "realistic.latency.odometry_s", "must be a whole number of timestep_s");
  }
  if (!whole_steps(realistic.latency.rotor_command_s)) {
    return fail(error, "realistic.latency.rotor_command_s", "must be a whole number of timestep_s");
  }
  return true;
}

bool SimParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

SimParams sim_params_from_yaml(const YAML::Node& node, const std::string& source_name) {
  return config::load_node<SimParams>(node, config::Source(source_name));
}

SimParams load_sim_params(const std::string& path) {
  return config::load_node<SimParams>(config::parse_file(path, "simulator params file"), config::Source(path));
}

}  // namespace tabv::sim
