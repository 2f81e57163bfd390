// build/bin/tabv — run graphs, look at the live DDS graph, run the benchmarks.
// Exit codes: 0 success, 1 a runtime failure (nothing found, a benchmark goal missed), 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "bench.hpp"
#include "params.hpp"
#ifdef TABV_HAVE_SYSTEM_BENCH
#include "world.hpp"
#endif
#include "run.hpp"
#include "tabv/runtime/error.hpp"
#ifdef TABV_HAVE_INTROSPECT
#include "tabv/introspect/commands.hpp"
#endif

namespace {

/// "tabv bag info": the subcommands that were parsed, for a one-line usage error.
std::string command_path(const CLI::App& app) {
  std::string path = "tabv";
  for (const CLI::App* cmd = &app;;) {
    const std::vector<CLI::App*> parsed = cmd->get_subcommands();
    if (parsed.empty()) return path;
    cmd = parsed.front();
    path += " " + cmd->get_name();
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tabv: the terrestrial-aerial bimodal vehicle navigation stack"};
  app.require_subcommand(1);
  int exit_code = 0;
  tabv::cli::register_run_command(app, &exit_code);
  tabv::cli::register_bench_command(app, &exit_code);
  tabv::cli::register_params_command(app, &exit_code);
#ifdef TABV_HAVE_SYSTEM_BENCH
  tabv::cli::register_world_command(app, &exit_code);
#endif
#ifdef TABV_HAVE_INTROSPECT
  tabv::introspect::register_commands(app, &exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // One line, as every other bad input (CLI11's own message adds a second one).
    std::fprintf(stderr, "%s: %s (see --help)\n", command_path(app).c_str(), e.what());
    return 2;
  } catch (const tabv::Error& e) {
    std::fprintf(stderr, "tabv: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tabv: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
