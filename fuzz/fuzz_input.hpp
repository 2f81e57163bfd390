#pragma once
// What every fuzz target shares: the input as text, and the rule for errors. A parser may reject
// bad input only by throwing its documented exception type, which the target catches; anything
// else (another exception escaping, abort, an ASan/UBSan report, a leak, a timeout) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

namespace tabv::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace tabv::fuzz
