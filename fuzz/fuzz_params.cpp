// Params: one YAML map of params read as every component library of the build reads its own
// (ComponentLibrary::check_params: the Params struct's types, ranges, unknown keys and consistency
// checks), and as the vehicle file (model::VehicleParams) and the simulator params file
// (sim::SimParams). Documented error: tabv::Error.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "tabv/model/vehicle_params.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/runtime/params.hpp"
#include "tabv/sim/sim_params.hpp"

namespace {
std::vector<std::unique_ptr<tabv::ComponentLibrary>>& libraries() {
  static std::vector<std::unique_ptr<tabv::ComponentLibrary>> libs;
  return libs;
}
}  // namespace

// The libraries are loaded once, before the first input (build-fuzz/lib, beside bin/).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // libFuzzer keeps the coverage counters of every instrumented library that was ever loaded;
  // installed_component_libraries() opens and closes each library to look at it, which would
  // leave libFuzzer writing into unmapped counters. RTLD_NODELETE keeps them all mapped.
  std::error_code ec;
  const std::filesystem::path lib_dir =
      std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() / ".." / "lib";
  for (const auto& entry : std::filesystem::directory_iterator(lib_dir, ec)) {
    if (entry.path().extension() == ".so") (void)dlopen(entry.path().c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  }
  for (const std::string& name : tabv::installed_component_libraries()) {
    try {
      auto lib = std::make_unique<tabv::ComponentLibrary>(name);
      if (lib->has_params()) libraries().push_back(std::move(lib));
    } catch (const tabv::Error& e) {
      std::fprintf(stderr, "fuzz_params: skipped %s: %s\n", name.c_str(), e.what());
    }
  }
  if (libraries().empty()) {
    std::fprintf(stderr, "fuzz_params: no component library with params found (build tabv_components)\n");
    std::abort();
  }
  std::fprintf(stderr, "fuzz_params: %zu component libraries\n", libraries().size());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  YAML::Node node;
  try {
    node = tabv::config::parse_text(tabv::fuzz::text_of(data, size), "fuzz.yaml");
  } catch (const tabv::Error&) {
    return 0;
  }
  for (const auto& lib : libraries()) {
    try {
      tabv::ParamSet set(node, "/fuzz/" + lib->plugin(), "fuzz.yaml");
      lib->check_params(&set);
    } catch (const tabv::Error&) {
    }
  }
  try {
    (void)tabv::model::vehicle_params_from_yaml(node, "fuzz.yaml");
  } catch (const tabv::Error&) {
  }
  try {
    (void)tabv::sim::sim_params_from_yaml(node, "fuzz.yaml");
  } catch (const tabv::Error&) {
  }
  return 0;
}
