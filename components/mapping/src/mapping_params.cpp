#include "tabv/mapping/mapping_params.hpp"

#include <cmath>
#include <sstream>

#include "tabv/config/config.hpp"

namespace tabv::mapping {

bool MappingParams::check_consistency(std::string* error) const {
  std::string message;
  {
    std::ostringstream s;
    bool finite_camera = true;
    for (double c : camera_position_B_m) finite_camera = finite_camera && std::isfinite(c);
    if (camera_position_B_m.size() != 3 || !finite_camera) {
      s << "camera_position_B_m: needs 3 finite numbers (got " << camera_position_B_m.size() << ")";
    } else if (max_points < 1) {
      s << "max_points: must be >= 1 (got " << max_points << ")";
    } else if (min_range_m >= max_range_m) {
      s << "min_range_m: must be below max_range_m " << max_range_m << " m (got " << min_range_m << ")";
    } else if (clamping_min >= occupancy_threshold || clamping_max <= occupancy_threshold) {
      s << "occupancy_threshold: must lie between clamping_min " << clamping_min << " and clamping_max " << clamping_max
        << " (got " << occupancy_threshold << ")";
    } else if (prob_hit <= occupancy_threshold) {
      s << "prob_hit: must exceed occupancy_threshold " << occupancy_threshold << " (got " << prob_hit << ")";
    }
    message = s.str();
  }
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

bool MappingParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

}  // namespace tabv::mapping
