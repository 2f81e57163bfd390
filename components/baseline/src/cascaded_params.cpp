#include "tabv/baseline/cascaded_params.hpp"

#include <sstream>
#include <type_traits>

#include "tabv/model/param_check.hpp"

namespace tabv::baseline {
namespace {

using model::RangeChecker;
using Spec = model::RangeSpec;

// Writes "key: value  # unit: doc" lines.
struct YamlWriter {
  std::ostringstream out;
  template <class T>
  void operator()(const char* key, const T& value, const Spec& spec) {
    out << key << ": ";
    if constexpr (std::is_same_v<T, bool>) {
      out << (value ? "true" : "false");
    } else {
      out << value;
    }
    out << "  # " << (spec.unit.empty() ? "" : spec.unit + ": ") << spec.doc << "\n";
  }
};

}  // namespace

std::string CascadedParams::ToYaml() const {
  CascadedParams copy = *this;
  YamlWriter writer;
  writer.out.precision(10);
  copy.visit(writer);
  return writer.out.str();
}

bool CascadedParams::IsValid(std::string* error) const {
  CascadedParams copy = *this;  // visit() takes a mutable object (it is also the loader's entry point)
  RangeChecker checker;
  copy.visit(checker);
  std::string message = checker.error;
  if (message.empty() && d_term_cutoff_hz >= 0.5 * inner_rate_hz) {
    std::ostringstream s;
    s << "d_term_cutoff_hz: must be below the Nyquist frequency " << 0.5 * inner_rate_hz << " Hz of inner_rate_hz (got "
      << d_term_cutoff_hz << ")";
    message = s.str();
  }
  if (message.empty()) return true;
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace tabv::baseline
