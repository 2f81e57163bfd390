// `tabv params NAME`: what a component reads from its graph entry's params, like `ros2 param
// describe`, from the library's registration (its Params struct), without running anything.
#include "params.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "tabv/config/config.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"

namespace tabv::cli {
namespace {

// NAME is a library (name or path) or a registered class name ("tabv::nmpc::NmpcComponent").
std::unique_ptr<ComponentLibrary> open(const std::string& name) {
  if (name.find("::") == std::string::npos) return std::make_unique<ComponentLibrary>(name);
  std::string known;
  for (const std::string& lib : installed_component_libraries()) {
    std::unique_ptr<ComponentLibrary> candidate;
    try {
      candidate = std::make_unique<ComponentLibrary>(lib);
    } catch (const Error&) {
      continue;  // not loadable here (e.g. built for another ABI): it cannot be the one asked for
    }
    if (candidate->plugin() == name) return candidate;
    known += (known.empty() ? "" : ", ") + candidate->plugin();
  }
  throw Error("no component library registers the class '" + name + "' (known: " + (known.empty() ? "none" : known) +
              ")");
}

}  // namespace

void register_params_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "params", "List a component's params (type, default, unit, range, doc) without running a graph");
  auto name = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  auto list = std::make_shared<bool>(false);
  cmd->add_option("component", *name,
                  "component library (tabv_nmpc_component, or a path to the .so) or its class "
                  "(tabv::nmpc::NmpcComponent)");
  cmd->add_flag("--markdown", *markdown, "print the table as Markdown (the format of the component READMEs)");
  cmd->add_flag("--list", *list, "list the component libraries and the classes they register");
  cmd->callback([=] {
    *exit_code = 0;
    if (*list) {
      for (const std::string& lib : installed_component_libraries()) {
        try {
          std::printf("%-32s %s\n", lib.c_str(), ComponentLibrary(lib).plugin().c_str());
        } catch (const Error& e) {
          std::fprintf(stderr, "tabv: warning: %s\n", e.what());  // listed, not usable (e.g. an old ABI)
        }
      }
      return;
    }
    if (name->empty()) throw Error("params: name a component library or class (or --list)");
    const std::unique_ptr<ComponentLibrary> lib = open(*name);
    if (!lib->has_params()) {
      throw Error("component '" + lib->plugin() + "' (" + lib->path() +
                  ") declares no Params struct, so its params cannot be listed");
    }
    const std::vector<config::Field> fields = lib->params();
    if (*markdown) {
      std::printf("%s", config::markdown_table(fields).c_str());
    } else {
      std::printf("%s (%s)\n%s", lib->plugin().c_str(), lib->path().c_str(), config::text_table(fields).c_str());
    }
  });
}

}  // namespace tabv::cli
