#include "tabv/model/vehicle_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tabv/config/config.hpp"

namespace tabv::model {
namespace {

constexpr double kSqrtHalf = 0.70710678118654752440;

std::string Format(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

bool Fail(std::string* error, const std::string& field, const std::string& reason) {
  if (error != nullptr) *error = field + ": " + reason;
  return false;
}

}  // namespace

Eigen::Vector3d VehicleParams::rotor_position_B(int i) const {
  // PX4 quad-X: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right (paper eq. 3 columns).
  static constexpr double kSignX[4] = {1.0, -1.0, 1.0, -1.0};
  static constexpr double kSignY[4] = {-1.0, 1.0, 1.0, -1.0};
  if (i < 0 || i > 3) throw std::out_of_range("rotor_position_B: rotor index must be 0..3");
  const double l = arm_length_m * kSqrtHalf;
  return Eigen::Vector3d(kSignX[i] * l, kSignY[i] * l, 0.0);
}

double VehicleParams::rotor_yaw_sign(int i) {
  if (i < 0 || i > 3) throw std::out_of_range("rotor_yaw_sign: rotor index must be 0..3");
  return i < 2 ? -1.0 : 1.0;
}

double VehicleParams::rotor_thrust_from_speed_N(double speed_rpm) const {
  return thrust_coeff_N_per_rpm2 * speed_rpm * speed_rpm;
}

double VehicleParams::rotor_speed_from_thrust_rpm(double thrust_N) const {
  return thrust_N > 0.0 ? std::sqrt(thrust_N / thrust_coeff_N_per_rpm2) : 0.0;
}

bool VehicleParams::check_consistency(std::string* error) const {
  const Eigen::Vector3d& J = inertia_diag_kgm2;
  for (int i = 0; i < 3; ++i) {
    if (J[i] > J[(i + 1) % 3] + J[(i + 2) % 3]) {
      return Fail(error, "inertia_diag_kgm2",
                  "violates the triangle inequality of a rigid body (component " + std::to_string(i) +
                      " exceeds the sum of the other two)");
    }
  }
  if (rotor_thrust_max_N <= rotor_thrust_min_N) {
    return Fail(error, "rotor_thrust_max_N", "must be > rotor_thrust_min_N (got " + Format(rotor_thrust_max_N) + ")");
  }
  if (4.0 * rotor_thrust_max_N <= mass_kg * gravity_mps2) {
    return Fail(error, "rotor_thrust_max_N",
                "4 x " + Format(rotor_thrust_max_N) + " N cannot lift the vehicle (hover thrust " +
                    Format(mass_kg * gravity_mps2) + " N)");
  }
  if (4.0 * rotor_thrust_min_N >= mass_kg * gravity_mps2) {
    return Fail(error, "rotor_thrust_min_N",
                "4 x " + Format(rotor_thrust_min_N) + " N is above the hover thrust; the vehicle could not descend");
  }
  return true;
}

bool VehicleParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

VehicleParams vehicle_params_from_yaml(const YAML::Node& node, const std::string& source_name) {
  return config::load_node<VehicleParams>(node, config::Source(source_name));
}

VehicleParams load_vehicle_params(const std::string& yaml_path) {
  return config::load_node<VehicleParams>(config::parse_file(yaml_path, "vehicle parameter file"),
                                          config::Source(yaml_path));
}

}  // namespace tabv::model
