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

TEST(TrajectoryFile, ErrorsNameLineAndKey) {
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, coeffs: [[0,0,0]], speed: 3}\n"),
            "t.yaml:2: unknown key 'speed' in a piece");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: -1, coeffs: [[0,0,0]]}\n"),
            "t.yaml:2: key 'duration_s' must be positive");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, mode: swim, coeffs: [[0,0,0]]}\n"),
            "t.yaml:2: key 'mode' must be aerial or terrestrial, got 'swim'");
  EXPECT_EQ(error_of("pieces:\n  - {duration_s: 1, coeffs: [[0,0]]}\n"),
            "t.yaml:2: each of 'coeffs' must be [x, y, z]");
  EXPECT_EQ(error_of("yaw_policy: up\npieces: []\n"),
            "t.yaml:1: key 'yaw_policy' must be along_velocity or constant, got 'up'");
  EXPECT_EQ(error_of("pieces: []\n"), "t.yaml:1: key 'pieces' must be a non-empty list");
}

}  // namespace
}  // namespace tabv::mission
