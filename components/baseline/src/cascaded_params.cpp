#include "tabv/baseline/cascaded_params.hpp"

#include <sstream>

#include "tabv/config/config.hpp"

namespace tabv::baseline {

std::string CascadedParams::ToYaml() const {
  // "key: value  # unit: doc" lines, from the same field list the loader uses.
  std::ostringstream out;
  for (const config::Field& f : config::describe(*this)) {
    out << f.path << ": " << f.value << "  # " << (f.spec.unit.empty() ? "" : f.spec.unit + ": ") << f.spec.doc << "\n";
  }
  return out.str();
}

bool CascadedParams::check_consistency(std::string* error) const {
  if (d_term_cutoff_hz < 0.5 * inner_rate_hz) return true;
  std::ostringstream s;
  s << "d_term_cutoff_hz: must be below the Nyquist frequency " << 0.5 * inner_rate_hz << " Hz of inner_rate_hz (got "
    << d_term_cutoff_hz << ")";
  if (error != nullptr) *error = s.str();
  return false;
}

bool CascadedParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

}  // namespace tabv::baseline
