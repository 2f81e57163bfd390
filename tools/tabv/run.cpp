// `tabv run GRAPH.yaml [--only a,b] [--domain N] [--seed N] [--duration S] [--realtime] [--json FILE]`
#include "run.hpp"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"

namespace tabv::cli {

namespace {
struct RunArgs {
  std::string graph;
  std::vector<std::string> only;
  std::optional<int> domain;
  uint64_t seed = 0;
  double duration_s = 0.0;
  bool realtime = false;
  std::string json;
};

int run(const RunArgs& args) {
  // Block the stop signals in every thread (DDS threads inherit the mask) and wait for them here.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  GraphSpec spec = load_graph_file(args.graph);
  RunOptions options;
  options.domain = args.domain;
  options.only = args.only;
  options.seed = args.seed;
  options.realtime = args.realtime;
  Graph graph(std::move(spec), options);
  graph.start();
  std::fprintf(stderr, "tabv run: %zu component(s) on domain %u: ", graph.component_names().size(),
               static_cast<unsigned>(graph.domain()));
  for (const auto& n : graph.component_names()) std::fprintf(stderr, "%s ", n.c_str());
  std::fprintf(stderr, "\n");
  std::fflush(stderr);

  const auto wall_start = std::chrono::steady_clock::now();
  const int64_t clock_start = graph.clock().now_ns();
  std::string reason = "duration elapsed";
  for (;;) {
    timespec wait{0, 50'000'000};
    int sig = sigtimedwait(&stop_signals, nullptr, &wait);
    if (sig == SIGINT || sig == SIGTERM) {
      reason = sig == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    if (args.duration_s > 0.0) {
      double elapsed = graph.sim_clock() != nullptr
                           ? static_cast<double>(graph.clock().now_ns() - clock_start) * 1e-9
                           : std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      if (graph.sim_clock() != nullptr && !graph.sim_clock()->started()) elapsed = 0.0;
      if (elapsed >= args.duration_s) break;
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  graph.stop();
  std::fprintf(stderr, "tabv run: stopped (%s) after %.3f s wall time\n", reason.c_str(), wall_s);
  if (!args.json.empty()) {
    nlohmann::json j;
    j["graph"] = args.graph;
    j["domain"] = graph.domain();
    j["components"] = graph.component_names();
    j["wall_time_s"] = wall_s;
    j["stop_reason"] = reason;
    j["seed"] = args.seed;
    std::ofstream out(args.json);
    if (!out) throw Error("--json: cannot write '" + args.json + "'");
    out << j.dump(2) << "\n";
  }
  return 0;
}
}  // namespace

void register_run_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run_cmd = app.add_subcommand("run", "Run the components of a graph file in this process");
  run_cmd->add_option("graph", args->graph, "Graph file (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--only", args->only, "Run only these components or processes (comma separated)")->delimiter(',');
  run_cmd->add_option("--domain", args->domain, "DDS domain id (default: graph, then TABV_DOMAIN_ID, then 0)")
      ->check(CLI::Range(0, 232));
  run_cmd->add_option("--seed", args->seed, "Seed for every component's random numbers");
  run_cmd->add_option("--duration", args->duration_s, "Stop after S seconds (sim time on a sim clock)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("--realtime", args->realtime, "Pace simulated time to the wall clock");
  run_cmd->add_option("--json", args->json, "Write a run summary to FILE");
  run_cmd->callback([args, exit_code] { *exit_code = run(*args); });
}

}  // namespace tabv::cli
