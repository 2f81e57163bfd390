// SimParams validation and strict YAML loading.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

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

TEST(SimParams, RealisticPlantFieldsAreCheckedAndNamed) {
  EXPECT_EQ(SimParams().plant, PlantProfile::kIdeal);  // the default stays the ideal plant
  const std::vector<std::pair<void (*)(RealisticPlantParams&), std::string>> cases = {
      {[](RealisticPlantParams& r) { r.latency.odometry_s = 0.0105; }, "realistic.latency.odometry_s:"},  // 10.5 steps
      {[](RealisticPlantParams& r) { r.latency.rotor_command_s = 0.0004; }, "realistic.latency.rotor_command_s:"},
      {[](RealisticPlantParams& r) { r.parameter_errors.com_offset_max_m = 0.005; },  // below the 1 cm minimum
       "realistic.parameter_errors.com_offset_max_m:"},
      {[](RealisticPlantParams& r) { r.ground_effect.max_thrust_ratio = 0.9; },
       "realistic.ground_effect.max_thrust_ratio:"},
      {[](RealisticPlantParams& r) { r.wind.gust_time_constant_s = 0.0; }, "realistic.wind.gust_time_constant_s:"},
      {[](RealisticPlantParams& r) { r.rotor_drag.coeff_kg_per_s.x() = -0.1; },
       "realistic.rotor_drag.coeff_kg_per_s[0]:"},
  };
  for (const auto& [spoil, field] : cases) {
    SimParams p;
    spoil(p.realistic);
    const std::string e = error_of(p);
    EXPECT_EQ(e.rfind(field, 0), 0u) << e;
  }
}

TEST(SimParams, YamlSelectsThePlantProfile) {
  const SimParams p = sim_params_from_yaml(
      config::parse_text("plant: realistic\nrealistic: {latency: {odometry_s: 0.02}, wind: {enabled: true}}\n",
                         "sim.yaml"),
      "sim.yaml");
  EXPECT_EQ(p.plant, PlantProfile::kRealistic);
  EXPECT_STREQ(to_string(p.plant), "realistic");
  EXPECT_DOUBLE_EQ(p.realistic.latency.odometry_s, 0.02);
  EXPECT_DOUBLE_EQ(p.realistic.latency.rotor_command_s, 0.005);  // default kept
  EXPECT_TRUE(p.realistic.wind.enabled);
  try {
    sim_params_from_yaml(config::parse_text("plant: real\n", "sim.yaml"), "sim.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("plant"), std::string::npos) << e.what();
  }
}

// The sim README's table of the plant profile's params is what describe() lists, so that the two
// cannot drift (the failure prints the table to paste between the README's markers).
TEST(SimParams, PlantNamesRoundTripAndOthersAreRefused) {
  for (PlantProfile plant : {PlantProfile::kIdeal, PlantProfile::kRealistic}) {
    ASSERT_TRUE(plant_from_name(to_string(plant)).has_value()) << to_string(plant);
    EXPECT_EQ(*plant_from_name(to_string(plant)), plant);
  }
  EXPECT_EQ(*plant_from_name("realistic"), PlantProfile::kRealistic);
  for (const char* bad : {"", "Ideal", "realistic ", "real", "?"}) EXPECT_FALSE(plant_from_name(bad)) << bad;
}

TEST(SimParams, ReadmeTableOfThePlantProfileIsCurrent) {
  std::vector<config::Field> fields;
  for (const config::Field& f : config::describe<SimParams>()) {
    if (f.path == "plant" || f.path.rfind("realistic.", 0) == 0) fields.push_back(f);
  }
  const std::string table = config::markdown_table(fields);
  std::ifstream in(std::string(TABV_SOURCE_DIR) + "/components/sim/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string begin = "<!-- SimParams plant profile table";
  const std::size_t a = text.find(begin);
  ASSERT_NE(a, std::string::npos) << "components/sim/README.md has no block starting with " << begin;
  const std::size_t body = text.find('\n', a) + 1;
  const std::size_t end = text.find("<!-- end SimParams plant profile table -->", body);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(text.substr(body, end - body), table) << "components/sim/README.md is out of date; the table is:\n"
                                                  << table;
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
