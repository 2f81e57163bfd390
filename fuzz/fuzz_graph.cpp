// Graph files: tabv::parse_graph (runtime/src/graph_file.cpp), the config loader's keys and the
// checks after them (names, namespaces, remaps, QoS profiles, processes, params_file merging).
// Documented error: tabv::Error.
#include <string>

#include "fuzz_input.hpp"
#include "tabv/config/config.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"

namespace {

// A params_file is read as given; a device (/dev/zero, /proc/self/fd/0) would be read forever or
// block. Which paths a graph may name is not the parser's business (issue 16, item 1), so inputs
// whose params_file holds a '/' are skipped: the target's working directory (tools/fuzz.sh) holds
// the plain files a params_file may name.
bool names_a_path(const YAML::Node& root) {
  if (!root.IsMap()) return false;
  const YAML::Node components = tabv::config::detail::child(root, "components");
  if (!components.IsSequence()) return false;
  for (const YAML::Node& c : components) {
    if (!c.IsMap()) continue;
    for (const auto& kv : c) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "params_file" &&
          (!kv.second.IsScalar() || kv.second.Scalar().find('/') != std::string::npos)) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tabv::fuzz::text_of(data, size);
  try {
    if (names_a_path(tabv::config::parse_text(text, "fuzz.yaml"))) return 0;
  } catch (const tabv::Error&) {
    // a syntax error: parse_graph below reports it the same way
  }
  try {
    const tabv::GraphSpec g = tabv::parse_graph(text, "fuzz.yaml");
    for (const tabv::ComponentSpec& c : g.components) (void)g.where(c);
  } catch (const tabv::Error&) {
  }
  return 0;
}
