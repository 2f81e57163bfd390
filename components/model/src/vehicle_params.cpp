#include "tabv/model/vehicle_params.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tabv::model {
namespace {

constexpr double kSqrtHalf = 0.70710678118654752440;

// One check: field name and reason, or empty field when valid.
struct Violation {
  std::string field;
  std::string reason;
};

std::string Format(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

Violation Check(const VehicleParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto must_be_positive = [](const char* field, double v) {
    return Violation{field, "must be a finite number > 0 (got " + Format(v) + ")"};
  };
  if (!positive(p.mass_kg)) return must_be_positive("mass_kg", p.mass_kg);
  for (int i = 0; i < 3; ++i) {
    if (!positive(p.inertia_diag_kgm2[i])) {
      return {"inertia_diag_kgm2", "component " + std::to_string(i) + " must be a finite number > 0 (got " +
                                       Format(p.inertia_diag_kgm2[i]) + ")"};
    }
  }
  const Eigen::Vector3d& J = p.inertia_diag_kgm2;
  for (int i = 0; i < 3; ++i) {
    if (J[i] > J[(i + 1) % 3] + J[(i + 2) % 3]) {
      return {"inertia_diag_kgm2", "violates the triangle inequality of a rigid body (component " + std::to_string(i) +
                                       " exceeds the sum of the other two)"};
    }
  }
  if (!positive(p.arm_length_m)) return must_be_positive("arm_length_m", p.arm_length_m);
  if (!positive(p.thrust_coeff_N_per_rpm2)) {
    return must_be_positive("thrust_coeff_N_per_rpm2", p.thrust_coeff_N_per_rpm2);
  }
  if (!positive(p.torque_coeff_Nm_per_rpm2)) {
    return must_be_positive("torque_coeff_Nm_per_rpm2", p.torque_coeff_Nm_per_rpm2);
  }
  if (!std::isfinite(p.rotor_thrust_min_N) || p.rotor_thrust_min_N < 0.0) {
    return {"rotor_thrust_min_N", "must be a finite number >= 0 (got " + Format(p.rotor_thrust_min_N) + ")"};
  }
  if (!std::isfinite(p.rotor_thrust_max_N) || p.rotor_thrust_max_N <= p.rotor_thrust_min_N) {
    return {"rotor_thrust_max_N", "must be finite and > rotor_thrust_min_N (got " + Format(p.rotor_thrust_max_N) + ")"};
  }
  if (!positive(p.gravity_mps2)) return must_be_positive("gravity_mps2", p.gravity_mps2);
  if (4.0 * p.rotor_thrust_max_N <= p.mass_kg * p.gravity_mps2) {
    return {"rotor_thrust_max_N", "4 x " + Format(p.rotor_thrust_max_N) + " N cannot lift the vehicle (hover thrust " +
                                      Format(p.mass_kg * p.gravity_mps2) + " N)"};
  }
  if (4.0 * p.rotor_thrust_min_N >= p.mass_kg * p.gravity_mps2) {
    return {"rotor_thrust_min_N",
            "4 x " + Format(p.rotor_thrust_min_N) + " N is above the hover thrust; the vehicle could not descend"};
  }
  if (!positive(p.wheel_radius_m)) return must_be_positive("wheel_radius_m", p.wheel_radius_m);
  if (!positive(p.track_width_m)) return must_be_positive("track_width_m", p.track_width_m);
  if (!std::isfinite(p.axle_offset_z_m) || p.axle_offset_z_m < 0.0) {
    return {"axle_offset_z_m",
            "must be a finite number >= 0 (axle below the body origin; got " + Format(p.axle_offset_z_m) + ")"};
  }
  if (!positive(p.motor_time_constant_up_s)) {
    return must_be_positive("motor_time_constant_up_s", p.motor_time_constant_up_s);
  }
  if (!positive(p.motor_time_constant_down_s)) {
    return must_be_positive("motor_time_constant_down_s", p.motor_time_constant_down_s);
  }
  if (!std::isfinite(p.rolling_resistance_coeff) || p.rolling_resistance_coeff < 0.0) {
    return {"rolling_resistance_coeff",
            "must be a finite number >= 0 (got " + Format(p.rolling_resistance_coeff) + ")"};
  }
  if (!positive(p.wheel_friction_coeff)) {
    return must_be_positive("wheel_friction_coeff", p.wheel_friction_coeff);
  }
  return {};
}

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }  // yaml-cpp lines are 0-based

[[noreturn]] void Fail(const std::string& source, int line, const std::string& key, const std::string& why) {
  std::ostringstream s;
  s << source;
  if (line > 0) s << ":" << line;
  s << ": " << key << ": " << why;
  throw std::runtime_error(s.str());
}

double ReadDouble(const YAML::Node& value, const std::string& source, const std::string& key) {
  if (!value.IsScalar()) Fail(source, LineOf(value), key, "expected a number");
  try {
    return value.as<double>();
  } catch (const YAML::Exception&) {
    Fail(source, LineOf(value), key, "expected a number, got '" + value.Scalar() + "'");
  }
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

bool VehicleParams::IsValid(std::string* error) const {
  const Violation v = Check(*this);
  if (v.field.empty()) return true;
  if (error != nullptr) *error = v.field + ": " + v.reason;
  return false;
}

VehicleParams vehicle_params_from_yaml(const YAML::Node& node, const std::string& source_name) {
  VehicleParams p;
  if (!node.IsDefined() || node.IsNull()) return p;
  if (!node.IsMap()) Fail(source_name, LineOf(node), "(top level)", "expected a mapping of vehicle parameters");

  const std::map<std::string, double*> scalars = {
      {"mass_kg", &p.mass_kg},
      {"arm_length_m", &p.arm_length_m},
      {"thrust_coeff_N_per_rpm2", &p.thrust_coeff_N_per_rpm2},
      {"torque_coeff_Nm_per_rpm2", &p.torque_coeff_Nm_per_rpm2},
      {"rotor_thrust_min_N", &p.rotor_thrust_min_N},
      {"rotor_thrust_max_N", &p.rotor_thrust_max_N},
      {"wheel_radius_m", &p.wheel_radius_m},
      {"track_width_m", &p.track_width_m},
      {"axle_offset_z_m", &p.axle_offset_z_m},
      {"gravity_mps2", &p.gravity_mps2},
      {"motor_time_constant_up_s", &p.motor_time_constant_up_s},
      {"motor_time_constant_down_s", &p.motor_time_constant_down_s},
      {"rolling_resistance_coeff", &p.rolling_resistance_coeff},
      {"wheel_friction_coeff", &p.wheel_friction_coeff},
  };
  std::map<std::string, int> line_of_key;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) Fail(source_name, LineOf(item.first), "(key)", "keys must be plain names");
    const std::string key = item.first.Scalar();
    const int line = LineOf(item.first);
    if (line_of_key.count(key) != 0) Fail(source_name, line, key, "duplicate key");
    line_of_key[key] = line;
    const auto it = scalars.find(key);
    if (it != scalars.end()) {
      *it->second = ReadDouble(item.second, source_name, key);
    } else if (key == "inertia_diag_kgm2") {
      const YAML::Node& v = item.second;
      if (!v.IsSequence() || v.size() != 3) {
        Fail(source_name, LineOf(v), key, "expected a list of 3 numbers [Ixx, Iyy, Izz]");
      }
      for (std::size_t i = 0; i < 3; ++i) {
        p.inertia_diag_kgm2[static_cast<Eigen::Index>(i)] = ReadDouble(v[i], source_name, key);
      }
    } else {
      Fail(source_name, line, key, "unknown key (known: the fields of tabv::model::VehicleParams)");
    }
  }
  const Violation v = Check(p);
  if (!v.field.empty()) {
    const auto it = line_of_key.find(v.field);
    // A default value cannot be invalid unless another field makes it so; name the field then.
    Fail(source_name, it != line_of_key.end() ? it->second : 0, v.field, v.reason);
  }
  return p;
}

VehicleParams load_vehicle_params(const std::string& yaml_path) {
  std::ifstream file(yaml_path);
  if (!file) throw std::runtime_error(yaml_path + ": cannot open vehicle parameter file");
  YAML::Node root;
  try {
    root = YAML::Load(file);
  } catch (const YAML::Exception& e) {
    Fail(yaml_path, e.mark.line + 1, "(syntax)", e.msg);
  }
  return vehicle_params_from_yaml(root, yaml_path);
}

}  // namespace tabv::model
