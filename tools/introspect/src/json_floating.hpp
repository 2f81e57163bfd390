#pragma once
// The JSON of floating-point values that sample_json writes (sample_json.hpp): a JSON number, or
// the strings "NaN", "Infinity" and "-Infinity", which JSON has no numbers for. Read back by
// sample_from_json and by the Foxglove conversion (foxglove.cpp).
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace tabv::introspect {

/// The value of `value` written that way; std::nullopt for anything else.
inline std::optional<double> json_floating(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (s == "Infinity") return std::numeric_limits<double>::infinity();
    if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
  }
  return std::nullopt;
}

}  // namespace tabv::introspect
