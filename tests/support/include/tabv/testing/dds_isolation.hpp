#pragma once
/// Test isolation for DDS: the one helper every suite uses.
#include <unistd.h>

#include <cstdlib>
#include <random>
#include <string>

namespace tabv::testing {

/// Gives this test process its own discovery tag and domain id (TABV_DDS_TAG, TABV_DOMAIN_ID, which
/// the runtime, the tools and child processes read) and drops CYCLONEDDS_URI, so that concurrent
/// tests (ctest -j) never see each other's samples. Idempotent; returns the domain id.
inline int isolate_dds() {
  static const int domain = [] {
    std::random_device rd;
    const unsigned salt = rd();
    const auto pid = static_cast<unsigned>(getpid());
    const std::string tag = "tabv-test-" + std::to_string(pid) + "-" + std::to_string(salt);
    const int id = static_cast<int>(1 + (pid + salt) % 200);
    setenv("TABV_DDS_TAG", tag.c_str(), 1);
    setenv("TABV_DOMAIN_ID", std::to_string(id).c_str(), 1);
    unsetenv("CYCLONEDDS_URI");
    return id;
  }();
  return domain;
}

}  // namespace tabv::testing
