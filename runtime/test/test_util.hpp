#pragma once
// Test helpers of the runtime's suite: DDS isolation (tests/support) and the component directory.
#include <string>

#include "tabv/testing/dds_isolation.hpp"

namespace tabv::test {
using testing::isolate_dds;
inline std::string lib_dir() { return std::string(TABV_BINARY_DIR) + "/lib"; }
}  // namespace tabv::test
