#pragma once
/// The error every configuration and load step throws (tier 1 of STYLE.md's three tiers). It lives
/// at the ground of the build, in tabv::config, so that the model library, the runtime and the
/// tools all throw and catch the same type; the runtime's error.hpp includes this header.
#include <stdexcept>
#include <string>

namespace tabv {

/// A configuration or load error. The message is complete: it names the file, line or component.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace tabv
