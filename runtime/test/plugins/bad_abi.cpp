// A library that claims another component ABI version, as a library built against an older or newer
// runtime would. The loader must refuse it before calling create.
#include "tabv/runtime/component.hpp"

extern "C" __attribute__((visibility("default"))) const tabv_component_info* tabv_component_v1() {
  static const tabv_component_info info{999u, "tabv::test::BadAbi", nullptr, nullptr};
  return &info;
}
