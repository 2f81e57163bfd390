#include "tabv/indi/indi_params.hpp"

#include <sstream>

#include "tabv/config/config.hpp"

namespace tabv::indi {

bool IndiParams::check_consistency(std::string* error) const {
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
  if (s.str().empty()) return true;
  if (error != nullptr) *error = s.str();
  return false;
}

bool IndiParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

}  // namespace tabv::indi
