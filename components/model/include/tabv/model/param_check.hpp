#pragma once
/// Range checking for params structs that list their fields in a `visit(v)` method with
/// `v("name", field, {unit, min, max, doc})` (the runtime's loading convention, see
/// runtime/include/tabv/runtime/params.hpp). Header-only and free of the runtime, so the cores
/// (INDI, the baseline, ...) validate their params with the same list the component loads them by:
///
///     bool MyParams::IsValid(std::string* error) const {
///       MyParams copy = *this;           // visit() takes a mutable object
///       model::RangeChecker checker;
///       copy.visit(checker);
///       ...
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>

namespace tabv::model {

/// Same shape as tabv::ParamSpec, so one braced list in visit() initialises either.
struct RangeSpec {
  std::string unit;
  std::optional<double> min;
  std::optional<double> max;
  std::string doc;
};

/// Checks every floating-point field against its range; keeps the first violation as
/// "<key>: must be ... (got <value>)".
struct RangeChecker {
  std::string error;
  template <class T>
  void operator()(const char* key, const T& value, const RangeSpec& spec) {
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

}  // namespace tabv::model
