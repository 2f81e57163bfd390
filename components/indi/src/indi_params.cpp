#include "tabv/indi/indi_params.hpp"

#include <sstream>

#include "tabv/model/param_check.hpp"

namespace tabv::indi {
using model::RangeChecker;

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
