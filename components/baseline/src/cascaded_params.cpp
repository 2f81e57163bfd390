#include "tabv/baseline/cascaded_params.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <type_traits>

namespace tabv::baseline {
namespace {

// Same shape as tabv::ParamSpec (the runtime's), so visit() initialises either from one braced list.
struct Spec {
  std::string unit;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

// Checks each numeric field against its range; keeps the first violation.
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
