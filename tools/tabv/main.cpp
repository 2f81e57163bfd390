// build/bin/tabv — run graphs, look at the live DDS graph, run the benchmarks.
// Exit codes: 0 success, 1 a runtime failure (nothing found, a benchmark goal missed), 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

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
    app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  } catch (const tabv::Error& e) {
    std::fprintf(stderr, "tabv: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tabv: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
