// Trajectory files: tabv::mission::parse_trajectory_yaml (std::runtime_error), then what the
// trajectory player does with one: model::Trajectory (std::invalid_argument) evaluated at its
// start, middle and end.
#include <stdexcept>
#include <string>

#include "fuzz_input.hpp"
#include "tabv/mission/trajectory_file.hpp"
#include "tabv/model/trajectory.hpp"
#include "tabv/model/vehicle_params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tabv::mission::TrajectoryFile file;
  try {
    file = tabv::mission::parse_trajectory_yaml(tabv::fuzz::text_of(data, size), "fuzz.yaml");
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    const tabv::model::Trajectory traj(file.pieces, file.yaw_policy, file.yaw_rad, tabv::model::VehicleParams());
    const double T = traj.duration_s();
    for (double t : {0.0, 0.5 * T, T}) (void)traj.evaluate(t);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
