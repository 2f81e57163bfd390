#pragma once
// Test isolation: every test process gets its own DDS discovery tag (and a domain id derived from
// its pid), so `ctest -j` never mixes samples of two tests.
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace tabv::test {
inline void isolate_dds() {
  static bool done = false;
  if (done) return;
  done = true;
  const std::string tag = "test-" + std::to_string(getpid()) + "-" + std::to_string(std::rand());
  setenv("TABV_DDS_TAG", tag.c_str(), 1);
  setenv("TABV_DOMAIN_ID", std::to_string(1 + getpid() % 200).c_str(), 1);
  unsetenv("CYCLONEDDS_URI");
}
inline std::string lib_dir() { return std::string(TABV_BINARY_DIR) + "/lib"; }
}  // namespace tabv::test
