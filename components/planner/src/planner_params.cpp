#include "tabv/planner/planner_params.hpp"

#include <sstream>
#include <type_traits>

#include "tabv/model/param_check.hpp"

namespace tabv::planner {
namespace {

// model::RangeChecker checks the floating-point fields; this adds the integer ones.
struct Checker {
  model::RangeChecker floats;
  std::string error;
  template <class T>
  void operator()(const char* key, const T& value, const model::RangeSpec& spec) {
    floats(key, value, spec);
    if (!error.empty()) return;
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      std::ostringstream s;
      if (spec.min && value < *spec.min) {
        s << key << ": must be >= " << *spec.min << " (got " << value << ")";
      } else if (spec.max && value > *spec.max) {
        s << key << ": must be <= " << *spec.max << " (got " << value << ")";
      }
      error = s.str();
    }
  }
  std::string first_error() const { return !floats.error.empty() ? floats.error : error; }
};

template <class P>
bool Check(const P& params, std::string extra, std::string* error) {
  P copy = params;
  Checker checker;
  copy.visit(checker);
  std::string message = checker.first_error();
  if (message.empty()) message = std::move(extra);
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

std::string OddCheck(const char* key, int value) {
  if (value % 2 == 1) return "";
  return std::string(key) + ": must be odd so that 0 is a sample (got " + std::to_string(value) + ")";
}

}  // namespace

bool PlannerLimits::IsValid(std::string* error) const {
  std::string extra;
  if (safety_distance_m < vehicle_radius_m) {
    extra = "safety_distance_m: must be >= vehicle_radius_m (the refinement keeps d_s, the check needs the radius)";
  }
  return Check(*this, extra, error);
}

bool SearchParams::IsValid(std::string* error) const {
  std::string extra = OddCheck("accel_levels", accel_levels);
  if (extra.empty()) extra = OddCheck("yaw_rate_levels", yaw_rate_levels);
  if (extra.empty()) extra = OddCheck("aerial_accel_levels", aerial_accel_levels);
  return Check(*this, extra, error);
}

bool RefinerOptions::IsValid(std::string* error) const { return Check(*this, "", error); }

bool VerifyParams::IsValid(std::string* error) const { return Check(*this, "", error); }

}  // namespace tabv::planner
