#pragma once
/// @file
/// Planning problem and path types shared by the front end, the back end and the facade.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tabv/model/dynamics.hpp"

namespace tabv::planner {

using model::Mode;

/// Where the plan starts. Terrestrial: p_W.z is replaced by the ground body height, the velocity is
/// speed_mps along the heading (negative = reversing).
struct StartState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< aerial start velocity
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< aerial start acceleration
  double heading_rad = 0.0;                       ///< body heading psi (terrestrial: the unicycle phi)
  double speed_mps = 0.0;                         ///< terrestrial signed longitudinal speed
  Mode mode = Mode::kTerrestrial;
};

/// In which modes a goal may be reached.
enum class GoalMode { kTerrestrial, kAerial, kAny };

/// Goal: position and, for a terrestrial arrival, a heading. The vehicle arrives at rest.
struct Goal {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;  ///< required for terrestrial arrivals (NaN = invalid goal)
  GoalMode mode = GoalMode::kTerrestrial;
};

/// One state of a front-end path. Point k > 0 is reached from point k-1 by a primitive of
/// duration_s flown or driven in piece_mode.
struct PathPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;              ///< unicycle heading (terrestrial), heading of the velocity (aerial)
  double speed_mps = 0.0;                ///< signed longitudinal speed (terrestrial)
  Mode mode = Mode::kTerrestrial;        ///< mode of this state
  Mode piece_mode = Mode::kTerrestrial;  ///< mode of the primitive that led here
  int direction = 1;                     ///< eta of that primitive
  double duration_s = 0.0;               ///< duration of that primitive (0 for the first point)
};

}  // namespace tabv::planner
