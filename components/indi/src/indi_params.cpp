#include "tabv/indi/indi_params.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <type_traits>

namespace tabv::indi {
namespace {

// Same shape as tabv::ParamSpec (the runtime's), so visit() initialises either from one braced list.
struct Spec {
  std::string unit;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

// Checks each numeric field against its range; remembers the first violation.
struct RangeChecker {
  std::string error;
  template <class T>
  void operator()(const char* key, const T& value, const Spec& spec) {
    if (!error.empty()) return;
    if constexpr (std::is_floating_point_v<T>) {
      std::ostringstream s;
      if (!std::isfinite(value)) {
        s << key << ": must be a finite number (got " << value << ")";
      } else if (spec.min && value < *spec.min) {
        s << key << ": must be >= " << *spec.min << " " << spec.unit << " (got " << value << ")";
      } else if (spec.max && value > *spec.max) {
        s << key << ": must be <= " << *spec.max << " " << spec.unit << " (got " << value << ")";
      }
      error = s.str();
    }
  }
};

}  // namespace

bool IndiParams::IsValid(std::string* error) const {
  IndiParams copy = *this;  // visit() takes a mutable object (it is also the loader's entry point)
  RangeChecker checker;
  copy.visit(checker);
  std::string message = checker.error;
  if (message.empty()) {
    const double period_s = 1.0 / rate_hz;
    std::ostringstream s;
    if (cutoff_hz >= 0.5 * rate_hz) {
      s << "cutoff_hz: must be below the Nyquist frequency " << 0.5 * rate_hz << " Hz of rate_hz (got " << cutoff_hz
        << ")";
    } else if (stale_command_timeout_s < period_s) {
      s << "stale_command_timeout_s: must be at least one update period " << period_s << " s (got "
        << stale_command_timeout_s << ")";
    } else if (sensor_timeout_s < period_s) {
      s << "sensor_timeout_s: must be at least one update period " << period_s << " s (got " << sensor_timeout_s << ")";
    }
    message = s.str();
  }
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace tabv::indi
