#include "tabv/planner/planner_params.hpp"

#include "tabv/config/config.hpp"

namespace tabv::planner {
namespace {

std::string OddCheck(const char* key, int value) {
  if (value % 2 == 1) return "";
  return std::string(key) + ": must be odd so that 0 is a sample (got " + std::to_string(value) + ")";
}

bool Fail(std::string* error, const std::string& message) {
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

bool PlannerLimits::check_consistency(std::string* error) const {
  if (safety_distance_m < vehicle_radius_m) {
    return Fail(
        error, "safety_distance_m: must be >= vehicle_radius_m (the refinement keeps d_s, the check needs the radius)");
  }
  if (escape_min_clearance_m > vehicle_radius_m) {
    return Fail(error, "escape_min_clearance_m: must be <= vehicle_radius_m (it lowers the radius for a start only)");
  }
  return true;
}

bool PlannerLimits::IsValid(std::string* error) const { return config::is_valid(*this, error); }

bool SearchParams::check_consistency(std::string* error) const {
  std::string extra = OddCheck("accel_levels", accel_levels);
  if (extra.empty()) extra = OddCheck("yaw_rate_levels", yaw_rate_levels);
  if (extra.empty()) extra = OddCheck("aerial_accel_levels", aerial_accel_levels);
  return Fail(error, extra);
}

bool SearchParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

bool RefinerOptions::IsValid(std::string* error) const { return config::is_valid(*this, error); }

bool VerifyParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

}  // namespace tabv::planner
