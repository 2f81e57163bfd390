#include <gtest/gtest.h>

#include "tabv/mission/trajectory_file.hpp"

namespace tabv::mission {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_trajectory_yaml(yaml, "t.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(TrajectoryFile, ParsesPieces) {
  const TrajectoryFile f = parse_trajectory_yaml(R"(
yaw_policy: constant
yaw_rad: 0.5
pieces:
  - {duration_s: 2, mode: aerial, coeffs: [[0, 0, 1], [1, 0, 0]]}
  - {duration_s: 1.5, mode: terrestrial, direction: -1, coeffs: [[2, 0, 0.12]]}
)",
                                                 "t.yaml");
  EXPECT_EQ(f.yaw_policy, model::YawPolicy::kConstant);
  EXPECT_EQ(f.yaw_rad, 0.5);
  ASSERT_EQ(f.pieces.size(), 2u);
  EXPECT_EQ(f.pieces[0].coeffs[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(f.pieces[0].coeffs[2], Eigen::Vector3d::Zero());
  EXPECT_EQ(f.pieces[1].mode, model::Mode::kTerrestrial);
  EXPECT_EQ(f.pieces[1].direction, -1);
}

// Texts of the config loader (the full key path, e.g. 'pieces[0].speed', instead of the old
// "unknown key 'speed' in a piece").
TEST(TrajectoryFile, ErrorsNameLineAndKey) {
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, coeffs: [[0,0,0]], speed: 3}\n"),
            "t.yaml:2: key 'pieces[0].speed' is unknown (known keys: duration_s, mode, direction, coeffs)");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: -1, coeffs: [[0,0,0]]}\n"),
            "t.yaml:2: key 'pieces[0].duration_s' = -1 is below its minimum 1e-06 s");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, mode: swim, coeffs: [[0,0,0]]}\n"),
            "t.yaml:2: key 'pieces[0].mode' expects aerial or terrestrial, got 'swim'");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, coeffs: [[0,0]]}\n"),
            "t.yaml:2: key 'pieces[0].coeffs[0]' expects a list of 3 numbers, got a list");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, coeffs: []}\n"),
            "t.yaml:2: key 'pieces[0].coeffs' must be a list of 1 to 6 [x, y, z] triples");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, direction: 0, coeffs: [[0,0,0]]}\n"),
            "t.yaml:2: key 'pieces[0].direction' must be 1 or -1");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1}\n"), "t.yaml:2: key 'pieces[0].coeffs' is required");
  EXPECT_EQ(error_of("yaw_policy: up\npieces: []\n"),
            "t.yaml:1: key 'yaw_policy' expects along_velocity or constant, got 'up'");
  EXPECT_EQ(error_of("pieces: []\n"), "t.yaml:1: key 'pieces' must be a non-empty list");
  EXPECT_EQ(error_of("yaw_rad: 1\n"), "t.yaml:1: key 'pieces' is required");
}

}  // namespace
}  // namespace tabv::mission
