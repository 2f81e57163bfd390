#pragma once
/// Trajectory files: a flat-output trajectory written out as polynomial pieces (the shape of
/// tabv::msgs::Trajectory), for scripted missions, demos and tests.
///
///     yaw_policy: along_velocity      # or constant (then yaw_rad is the aerial heading)
///     yaw_rad: 0.0
///     pieces:
///       - duration_s: 10.0
///         mode: aerial                # or terrestrial
///         direction: 1                # eta: 1 forward, -1 backward
///         coeffs: [[0, 0, 1]]         # (x, y, z) of tau^0, tau^1, ... (up to 6; missing = 0)
///
/// Loading is strict: unknown keys, wrong types and impossible values are errors naming the file,
/// the line and the key.
#include <string>
#include <vector>

#include "tabv/model/trajectory.hpp"

namespace tabv::mission {

struct TrajectoryFile {
  std::vector<model::TrajectoryPiece> pieces;
  model::YawPolicy yaw_policy = model::YawPolicy::kAlongVelocity;
  double yaw_rad = 0.0;
};

/// Throws std::runtime_error "<file>:<line>: <what>".
TrajectoryFile load_trajectory_file(const std::string& path);
TrajectoryFile parse_trajectory_yaml(const std::string& text, const std::string& name_for_errors);

}  // namespace tabv::mission
