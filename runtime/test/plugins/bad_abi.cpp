// A library that claims another component ABI version, as a library built against an older or newer
// runtime would. The loader must refuse it from its file, before loading it: its constructor (which
// marks the process environment) must not run.
#include <cstdlib>

#include "tabv/runtime/component.hpp"

extern "C" __attribute__((visibility("default"))) const uint32_t tabv_component_abi = 999u;

extern "C" __attribute__((visibility("default"))) const tabv_component_info* tabv_component_v1() {
  static const tabv_component_info info{999u, "tabv::test::BadAbi", nullptr, nullptr};
  return &info;
}

__attribute__((constructor)) static void mark_loaded() { setenv("TABV_TEST_BAD_ABI_LOADED", "1", 1); }
