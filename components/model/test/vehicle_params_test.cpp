#include "tabv/model/vehicle_params.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include "tabv/config/config.hpp"

namespace tabv::model {
namespace {

// Writes text to a temporary file and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(TABV_BINARY_DIR) + "/model_test_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    load_vehicle_params(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleParams, DefaultsAreTableIAndValid) {
  const VehicleParams p;
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.91);
  EXPECT_DOUBLE_EQ(p.inertia_diag_kgm2.x(), 7.7e-3);
  EXPECT_DOUBLE_EQ(p.inertia_diag_kgm2.y(), 3.4e-3);
  EXPECT_DOUBLE_EQ(p.inertia_diag_kgm2.z(), 7.3e-3);
  EXPECT_DOUBLE_EQ(p.arm_length_m, 0.23);
  EXPECT_DOUBLE_EQ(p.thrust_coeff_N_per_rpm2, 1.7e-8);
  EXPECT_DOUBLE_EQ(p.torque_coeff_Nm_per_rpm2, 3.7e-10);
  EXPECT_DOUBLE_EQ(p.gravity_mps2, 9.81);
  EXPECT_DOUBLE_EQ(p.motor_time_constant_up_s, 0.0125);
  EXPECT_DOUBLE_EQ(p.motor_time_constant_down_s, 0.025);
}

TEST(VehicleParams, HoverIsAbout11500RpmAndMaxThrustIs2p3TimesHover) {
  const VehicleParams p;
  const double per_rotor = 0.91 * 9.81 / 4.0;
  EXPECT_NEAR(p.hover_thrust_N(), 0.91 * 9.81, 1e-12);
  const double rpm = p.rotor_speed_from_thrust_rpm(per_rotor);
  EXPECT_NEAR(rpm, std::sqrt(per_rotor / 1.7e-8), 1e-9);
  EXPECT_NEAR(rpm, 11460.0, 10.0);
  EXPECT_NEAR(p.rotor_thrust_from_speed_N(rpm), per_rotor, 1e-12);
  EXPECT_NEAR(p.rotor_thrust_max_N / per_rotor, 2.3, 0.01);
  EXPECT_EQ(p.rotor_speed_from_thrust_rpm(-1.0), 0.0);
}

TEST(VehicleParams, RotorGeometryIsPx4QuadX) {
  const VehicleParams p;
  const double l = 0.23 / std::sqrt(2.0);
  // 1 front-right, 2 rear-left, 3 front-left, 4 rear-right.
  const double expected[4][2] = {{l, -l}, {-l, l}, {l, l}, {-l, -l}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.rotor_position_B(i).x(), expected[i][0], 1e-15) << i;
    EXPECT_NEAR(p.rotor_position_B(i).y(), expected[i][1], 1e-15) << i;
    EXPECT_EQ(p.rotor_position_B(i).z(), 0.0);
    EXPECT_NEAR(p.rotor_position_B(i).norm(), 0.23, 1e-15);
  }
  EXPECT_EQ(VehicleParams::rotor_yaw_sign(0), -1.0);
  EXPECT_EQ(VehicleParams::rotor_yaw_sign(1), -1.0);
  EXPECT_EQ(VehicleParams::rotor_yaw_sign(2), 1.0);
  EXPECT_EQ(VehicleParams::rotor_yaw_sign(3), 1.0);
  EXPECT_THROW(p.rotor_position_B(4), std::out_of_range);
  EXPECT_NEAR(p.contact_height_m(), p.wheel_radius_m + p.axle_offset_z_m, 1e-15);
  EXPECT_NEAR(p.torque_to_thrust_ratio_m(), 3.7e-10 / 1.7e-8, 1e-15);
}

TEST(VehicleParams, IsValidNamesTheBadField) {
  std::string error;
  VehicleParams p;
  p.mass_kg = -1.0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("mass_kg:", 0), 0u) << error;

  p = VehicleParams();
  p.inertia_diag_kgm2 = Eigen::Vector3d(1.0, 0.1, 0.1);  // violates the triangle inequality
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("inertia_diag_kgm2:", 0), 0u) << error;

  p = VehicleParams();
  p.rotor_thrust_max_N = 2.0;  // 4 x 2 N < m g
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("rotor_thrust_max_N:", 0), 0u) << error;

  p = VehicleParams();
  p.wheel_radius_m = std::nan("");
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("wheel_radius_m:", 0), 0u) << error;
}

TEST(VehicleParams, ConfigFileLoadsAndMatchesDefaults) {
  const std::string path = std::string(TABV_SOURCE_DIR) + "/config/vehicle.yaml";
  const VehicleParams p = load_vehicle_params(path);
  const VehicleParams d;
  EXPECT_DOUBLE_EQ(p.mass_kg, d.mass_kg);
  EXPECT_TRUE(p.inertia_diag_kgm2.isApprox(d.inertia_diag_kgm2));
  EXPECT_DOUBLE_EQ(p.arm_length_m, d.arm_length_m);
  EXPECT_DOUBLE_EQ(p.thrust_coeff_N_per_rpm2, d.thrust_coeff_N_per_rpm2);
  EXPECT_DOUBLE_EQ(p.torque_coeff_Nm_per_rpm2, d.torque_coeff_Nm_per_rpm2);
  EXPECT_DOUBLE_EQ(p.rotor_thrust_min_N, d.rotor_thrust_min_N);
  EXPECT_DOUBLE_EQ(p.rotor_thrust_max_N, d.rotor_thrust_max_N);
  EXPECT_DOUBLE_EQ(p.wheel_radius_m, d.wheel_radius_m);
  EXPECT_DOUBLE_EQ(p.track_width_m, d.track_width_m);
  EXPECT_DOUBLE_EQ(p.axle_offset_z_m, d.axle_offset_z_m);
  EXPECT_DOUBLE_EQ(p.gravity_mps2, d.gravity_mps2);
  EXPECT_DOUBLE_EQ(p.motor_time_constant_up_s, d.motor_time_constant_up_s);
  EXPECT_DOUBLE_EQ(p.motor_time_constant_down_s, d.motor_time_constant_down_s);
  EXPECT_DOUBLE_EQ(p.rolling_resistance_coeff, d.rolling_resistance_coeff);
  EXPECT_DOUBLE_EQ(p.wheel_friction_coeff, d.wheel_friction_coeff);
  // Every field is present in the file (so the file documents all of them).
  const YAML::Node root = config::parse_file(path);
  EXPECT_EQ(root.size(), 15u);
}

TEST(VehicleParams, LoadsOverridesAndKeepsDefaultsForMissingKeys) {
  const std::string path = WriteTemp("override", "mass_kg: 1.2\ninertia_diag_kgm2: [0.01, 0.01, 0.015]\n");
  const VehicleParams p = load_vehicle_params(path);
  EXPECT_DOUBLE_EQ(p.mass_kg, 1.2);
  EXPECT_DOUBLE_EQ(p.inertia_diag_kgm2.z(), 0.015);
  EXPECT_DOUBLE_EQ(p.arm_length_m, 0.23);
}

TEST(VehicleParams, UnknownKeyNamesFileLineAndKey) {
  const std::string path = WriteTemp("unknown", "mass_kg: 0.91\n# comment\nmass_g: 910\n");
  EXPECT_EQ(LoadError(path).rfind(path + ":3: key 'mass_g' is unknown (known keys: mass_kg, inertia_diag_kgm2,", 0), 0u)
      << LoadError(path);
}

TEST(VehicleParams, WrongTypeNamesFileLineAndKey) {
  const std::string path = WriteTemp("wrong_type", "mass_kg: 0.91\narm_length_m: long\n");
  EXPECT_EQ(LoadError(path).rfind(path + ":2: key 'arm_length_m' expects a number, got 'long'", 0), 0u)
      << LoadError(path);
  const std::string path2 = WriteTemp("wrong_type2", "inertia_diag_kgm2: 0.01\n");
  EXPECT_EQ(LoadError(path2).rfind(path2 + ":1: key 'inertia_diag_kgm2' expects a list of 3 numbers", 0), 0u)
      << LoadError(path2);
  const std::string path3 = WriteTemp("wrong_type3", "gravity_mps2: [9.81]\n");
  EXPECT_EQ(LoadError(path3).rfind(path3 + ":1: key 'gravity_mps2' expects a number, got a list", 0), 0u)
      << LoadError(path3);
}

TEST(VehicleParams, ImpossibleValueNamesFileLineAndKey) {
  const std::string path = WriteTemp("impossible", "mass_kg: 0.91\n\nwheel_radius_m: -0.1\n");
  EXPECT_EQ(LoadError(path).rfind(path + ":3: key 'wheel_radius_m' = -0.1 is below its minimum 0.005 m", 0), 0u)
      << LoadError(path);
  const std::string path2 = WriteTemp("duplicate", "mass_kg: 0.91\nmass_kg: 0.95\n");
  EXPECT_EQ(LoadError(path2).rfind(path2 + ":2: key 'mass_kg' is given twice", 0), 0u) << LoadError(path2);
}

TEST(VehicleParams, MissingOrBrokenFileNamesTheFile) {
  EXPECT_NE(LoadError("/nonexistent/vehicle.yaml").find("/nonexistent/vehicle.yaml"), std::string::npos);
  const std::string path = WriteTemp("syntax", "mass_kg: [0.91\n");
  EXPECT_EQ(LoadError(path).rfind(path + ":", 0), 0u) << LoadError(path);
  const std::string path2 = WriteTemp("not_map", "- 1\n- 2\n");
  EXPECT_NE(LoadError(path2).find("expects a map, got a list"), std::string::npos) << LoadError(path2);
}

TEST(VehicleParams, FromYamlNodeUsesSourceName) {
  const YAML::Node node = YAML::Load("mass_kg: 1.0\nfoo: 1\n");
  try {
    vehicle_params_from_yaml(node, "graph.yaml/sim.vehicle");
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("graph.yaml/sim.vehicle:2: key 'foo' is unknown", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace tabv::model
