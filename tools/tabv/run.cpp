// `tabv run GRAPH.yaml [--only a,b] [--domain N] [--seed N] [--duration S] [--realtime] [--json FILE]
//  [--report FILE] [--world FILE] [--goals FILE] [--allow-library-paths]`
#include "run.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "realtime_report.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#ifdef TABV_HAVE_SYSTEM_BENCH
#include "tabv/bench/navigation.hpp"
#endif

namespace tabv::cli {

namespace {

// Ctrl-C. The first SIGINT or SIGTERM while the graph runs asks it to stop (the run loop polls
// g_stop_signal, then stops and destroys the components); a second one, or the first while the
// graph is still loading (a constructor that hangs), ends the process at once with status 128 +
// the signal. Handlers, not blocked signals, so that no phase of the run can hold them.
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_loading{true};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "used from a signal handler");

void on_stop_signal(int sig) {
  if (g_loading.load() || g_stop_signal.load() != 0) {
    const char msg[] = "\ntabv run: stopped at once (a second signal, or a signal while the graph loads)\n";
    const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)ignored;
    _exit(128 + sig);
  }
  g_stop_signal.store(sig);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : "SIGTERM"; }

struct RunArgs {
  std::string graph;
  std::vector<std::string> only;
  std::optional<int> domain;
  uint64_t seed = 0;
  double duration_s = 0.0;
  bool realtime = false;
  std::string json;
  std::string report;
  std::string world;
  std::string goals;
  std::string plant;
  bool allow_library_paths = false;
};

bool has_component(const GraphSpec& spec, const std::string& library) {
  for (const auto& c : spec.components) {
    if (c.library == library) return true;
  }
  return false;
}

void write_file(const std::string& path, const std::string& text, const char* what) {
  std::ofstream out(path);
  out << text;
  if (!out) throw Error(std::string(what) + ": cannot write '" + path + "'");
}

#ifdef TABV_HAVE_SYSTEM_BENCH
// A navigation graph (one with the mission component) runs through the navigation harness: a
// progress line while it runs, a summary at the end, --json and --report.
int run_navigation_graph(const RunArgs& args) {
  bench::NavigationOptions o;
  o.graph_file = args.graph;
  if (!args.world.empty()) o.world_file = args.world;
  if (!args.goals.empty()) o.goals_file = args.goals;
  if (!args.plant.empty()) o.plant = args.plant;
  o.seed = args.seed;
  o.realtime = args.realtime;
  o.allow_library_paths = args.allow_library_paths;
  if (args.duration_s > 0.0) o.max_sim_time_s = args.duration_s;
  o.keep_path = !args.report.empty();  // only the report draws it: memory stays flat on long runs
  const bool tty = isatty(fileno(stderr)) != 0;
  o.progress = [tty, last = std::chrono::steady_clock::time_point()](const bench::NavigationProgress& p) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (!tty && now - last < std::chrono::seconds(5)) return;  // plain lines, every 5 s
    last = now;
    std::fprintf(stderr, "%ssim %6.1f s  wall %6.1f s  distance %6.1f m  goals %d/%d  %s  replans %d  collisions %d%s",
                 tty ? "\r" : "", p.sim_time_s, p.wall_time_s, p.distance_m, p.goals_reached, p.goals_total,
                 p.aerial ? "flying " : "driving", p.replans, p.collisions, tty ? "  " : "\n");
    std::fflush(stderr);
  };
  // Polled from the harness's run loop only, once the graph is loaded and started.
  o.should_stop = [] {
    g_loading = false;
    return g_stop_signal.load() != 0;
  };
  const bench::NavigationResult r = bench::run_navigation(o);
  std::fprintf(stderr, "\n");
  std::fprintf(stderr,
               "tabv run: navigation %s%s%s: %d of %d goals, %.1f m (%.1f m flown), %.1f s sim in %.1f s wall "
               "(x%.1f), %d replans, %d collisions, tracking RMSE %.3f m, energy %.0f J\n",
               r.success ? "succeeded" : "failed", r.success ? "" : " - ", r.failure.c_str(), r.goals_reached,
               r.goals_total, r.distance_m, r.flight_distance_m, r.sim_time_s, r.wall_time_s, r.real_time_factor,
               r.replans, r.collisions, r.tracking_rmse_m, r.energy_J);
  if (args.realtime) print_realtime_report(r.realtime, stderr);
  if (!args.json.empty()) {
    nlohmann::json j = bench::to_json(r);
    j["realtime"] = args.realtime ? realtime_json(r.realtime) : nlohmann::json{{"applicable", false}};
    write_file(args.json, j.dump(2) + "\n", "--json");
  }
  if (!args.report.empty()) {
    write_file(args.report, bench::html_report(r), "--report");
    std::fprintf(stderr, "tabv run: report in %s (open it in a browser)\n", args.report.c_str());
  }
  return r.success ? 0 : 1;
}
#endif

int run(const RunArgs& args) {
  install_stop_handlers();
  GraphSpec spec = load_graph_file(args.graph);
#ifdef TABV_HAVE_SYSTEM_BENCH
  if (args.only.empty() && has_component(spec, "tabv_mission_component")) return run_navigation_graph(args);
  // A navigation graph run in parts: its planner gets the same geofence as in the whole graph.
  if (has_component(spec, "tabv_mission_component")) bench::fence_planner_to_world(&spec, args.graph);
#endif
  if (!args.report.empty() || !args.world.empty() || !args.goals.empty() || !args.plant.empty()) {
    throw Error("--report, --world, --goals and --plant need a navigation graph (one with tabv_mission_component)");
  }
  RunOptions options;
  options.domain = args.domain;
  options.only = args.only;
  options.seed = args.seed;
  options.realtime = args.realtime;
  options.allow_library_paths = args.allow_library_paths;
  Graph graph(std::move(spec), options);
  graph.start();
  g_loading = false;
  std::fprintf(stderr, "tabv run: %zu component(s) on domain %u: ", graph.component_names().size(),
               static_cast<unsigned>(graph.domain()));
  for (const auto& n : graph.component_names()) std::fprintf(stderr, "%s ", n.c_str());
  std::fprintf(stderr, "\n");
  std::fflush(stderr);

  const auto wall_start = std::chrono::steady_clock::now();
  const int64_t clock_start = graph.clock().now_ns();
  std::string reason = "duration elapsed";
  std::vector<std::string> failures;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (const int sig = g_stop_signal.load(); sig != 0) {
      reason = signal_name(sig);
      break;
    }
    // A component reported that the run is no longer valid (a lockstep timeout): it ends here.
    failures = graph.run_failures();
    if (!failures.empty()) {
      reason = "run failed";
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
  for (const std::string& f : failures) std::fprintf(stderr, "tabv run: error: %s\n", f.c_str());
  const RealtimeReport realtime = graph.realtime_report();
  if (args.realtime) print_realtime_report(realtime, stderr);
  if (!args.json.empty()) {
    nlohmann::json j;
    j["graph"] = args.graph;
    j["domain"] = graph.domain();
    j["components"] = graph.component_names();
    j["wall_time_s"] = wall_s;
    j["stop_reason"] = reason;
    j["errors"] = failures;
    j["seed"] = args.seed;
    j["realtime"] = args.realtime ? realtime_json(realtime) : nlohmann::json{{"applicable", false}};
    std::ofstream out(args.json);
    if (!out) throw Error("--json: cannot write '" + args.json + "'");
    out << j.dump(2) << "\n";
  }
  return failures.empty() ? 0 : 1;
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
  run_cmd->add_flag("--realtime", args->realtime,
                    "Pace simulated time to the wall clock; at the end, report whether every declared loop kept "
                    "its rate (also in --json: 'realtime')");
  run_cmd->add_option("--json", args->json, "Write a run summary to FILE (a navigation graph: its metrics)");
  run_cmd->add_option("--report", args->report, "Navigation graphs: write an HTML run report to FILE");
  run_cmd->add_option("--world", args->world, "Navigation graphs: the simulator's world file")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--goals", args->goals, "Navigation graphs: the mission's goal file")->check(CLI::ExistingFile);
  run_cmd
      ->add_option("--plant", args->plant,
                   "Navigation graphs: the simulator's plant profile, ideal or realistic (default: the graph's)")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  run_cmd->add_flag("--allow-library-paths", args->allow_library_paths,
                    "Accept 'library:' values that are paths (default: names, looked up in the build's lib/, then "
                    "the graph's 'libraries:')");
  run_cmd->callback([args, exit_code] { *exit_code = run(*args); });
}

}  // namespace tabv::cli
