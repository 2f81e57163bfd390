// SimParams validation and strict YAML loading.
#include <gtest/gtest.h>
#include "tabv/config/config.hpp"

#include "tabv/sim/sim_params.hpp"

namespace tabv::sim {
namespace {

std::string error_of(const SimParams& p) {
  std::string e;
  EXPECT_FALSE(p.IsValid(&e));
  return e;
}

TEST(SimParams, DefaultsAreValidAndMatchTheIssue) {
  const SimParams p;
  std::string e;
  EXPECT_TRUE(p.IsValid(&e)) << e;
  EXPECT_LE(p.timestep_s, 1e-3);
  EXPECT_DOUBLE_EQ(p.imu.rate_hz, 1000.0);
  EXPECT_EQ(p.depth.width_px, 160);
  EXPECT_EQ(p.depth.height_px, 120);
  EXPECT_NEAR(p.depth.horizontal_fov_rad * 180.0 / 3.141592653589793, 87.0, 1e-9);
  EXPECT_NEAR(p.depth.vertical_fov_rad * 180.0 / 3.141592653589793, 58.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.depth.min_depth_m, 0.2);
  EXPECT_DOUBLE_EQ(p.depth.max_depth_m, 8.0);
}

TEST(SimParams, InvalidFieldsAreNamed) {
  SimParams p;
  p.timestep_s = 0.002;
  EXPECT_EQ(error_of(p).rfind("timestep_s:", 0), 0u);
  p = SimParams();
  p.contact_time_constant_s = 0.001;
  EXPECT_EQ(error_of(p).rfind("contact_time_constant_s:", 0), 0u);
  p = SimParams();
  p.imu.rate_hz = 2000.0;
  EXPECT_EQ(error_of(p).rfind("imu.rate_hz:", 0), 0u);
  p = SimParams();
  p.depth.max_depth_m = 0.1;
  EXPECT_EQ(error_of(p).rfind("depth.max_depth_m:", 0), 0u);
  p = SimParams();
  p.mismatch.mass_scale = -1.0;
  EXPECT_EQ(error_of(p).rfind("mismatch.mass_scale:", 0), 0u);
  p = SimParams();
  p.rotor_speed.noise_sigma_rpm = std::nan("");
  EXPECT_EQ(error_of(p).rfind("rotor_speed.noise_sigma_rpm:", 0), 0u);
}

TEST(SimParams, YamlLoadsNestedKeys) {
  const YAML::Node n = config::parse_text(
      "timestep_s: 0.0005\nintegrator: euler\nimu: {rate_hz: 500}\n"
      "depth: {width_px: 80, height_px: 60, rate_hz: 30, points_in_world_frame: false}\n"
      "mismatch: {com_offset_B_m: [0.01, 0, 0]}\n",
      "sim.yaml");
  const SimParams p = sim_params_from_yaml(n, "sim.yaml");
  EXPECT_DOUBLE_EQ(p.timestep_s, 0.0005);
  EXPECT_EQ(p.integrator, Integrator::kEuler);
  EXPECT_DOUBLE_EQ(p.imu.rate_hz, 500.0);
  EXPECT_EQ(p.depth.width_px, 80);
  EXPECT_FALSE(p.depth.points_in_world_frame);
  EXPECT_DOUBLE_EQ(p.mismatch.com_offset_B_m.x(), 0.01);
  EXPECT_DOUBLE_EQ(p.odometry.rate_hz, 200.0);  // default kept
}

TEST(SimParams, YamlErrorsNameSourceLineAndKey) {
  auto message = [](const std::string& yaml) {
    try {
      sim_params_from_yaml(config::parse_text(yaml, "graph.yaml"), "graph.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("timestep_s: 0.001\nimu: {rate_hz: 1000, gyro_nosie: 1}\n");
  EXPECT_NE(m.find("graph.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("imu.gyro_nosie"), std::string::npos) << m;
  m = message("integrator: verlet\n");
  EXPECT_NE(m.find("integrator"), std::string::npos) << m;
  m = message("depth: {rate_hz: fast}\n");
  EXPECT_NE(m.find("depth.rate_hz"), std::string::npos) << m;
  m = message("odometry:\n  rate_hz: 5000\n");
  EXPECT_NE(m.find("graph.yaml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("odometry.rate_hz"), std::string::npos) << m;
  m = message("frame_half_size_m: [0.1, 0.1]\n");
  EXPECT_NE(m.find("frame_half_size_m"), std::string::npos) << m;
}

}  // namespace
}  // namespace tabv::sim
