// bench_planning (tabv bench planning): the paper's planning benchmark (Sec. VI-C, Fig. 8). Per trial
// a seeded 50 x 50 m forest (config/worlds/forest50.yaml drawn with seed S + i: low and tall pillars
// and a full-width fence), the map known (the world's ground-truth ESDF), one plan from the start
// near one corner to the goal near the opposite one; a trial succeeds when the planner returns a
// trajectory that an independent dense check on the TRUE world accepts (tabv/bench/planning.hpp).
// Prints a table beside the paper's figures, a progress bar on stderr; --json, --dump, --svg.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include "tabv/bench/planning.hpp"

int main(int argc, char** argv) {
  CLI::App app{"bench_planning: the paper's planning benchmark in seeded 50 x 50 m forests (tabv bench planning)"};
  tabv::bench::PlanningOptions o;
  std::string json_file, svg_file;
  int svg_trial = -1;
  bool quiet = false;
  app.add_option("--trials", o.trials, "number of seeded worlds (default 500)")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", o.seed, "seed of the first trial (trial i uses seed + i)");
  bool no_compare = false;
  app.add_option("--planner", o.planner,
                 "planner: proposed (default) or previous (the RA-L 2022-style baseline; the proposed planner runs "
                 "on the same trials beside it unless --no-compare)")
      ->check(CLI::IsMember({"proposed", "previous"}));
  app.add_flag("--no-compare", no_compare, "with --planner previous: do not also run the proposed planner");
  app.add_option("--json", json_file, "write the results as JSON");
  app.add_option("--dump", o.dump_dir, "write each trial's world (seed, obstacles) and trajectory pieces as JSON here");
  app.add_option("--svg", svg_file, "write an SVG of one trial from above (see --svg-trial)");
  app.add_option("--svg-trial", svg_trial, "trial of the SVG (default: the first success, else trial 0)");
  app.add_option("--world", o.world_file, "world file (default: config/worlds/forest50.yaml)");
  app.add_option("--esdf-resolution", o.esdf_resolution_m, "ground-truth ESDF resolution, m (default 0.1)")
      ->check(CLI::Range(0.02, 1.0));
  app.add_option("--check-period", o.check.check_period_s, "sampling of the independent check, s (default 0.002)")
      ->check(CLI::Range(1e-4, 0.1));
  double search_budget = 0.0;
  app.add_option("--search-time", search_budget, "wall-time budget of one search, s (default: the planner's, 1 s)")
      ->check(CLI::Range(0.001, 600.0));
  app.add_flag("--strict-map", o.check.strict_map,
               "a trajectory that leaves the world's bounds or rises above its ceiling fails (default: reported only)");
  app.add_flag("--quiet", quiet, "no progress bar");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (search_budget > 0.0) o.search_time_budget_s = search_budget;
  o.compare_with_proposed = !no_compare;
  int successes = 0;
  if (!quiet) {
    o.progress = [&successes](int i, int n, const tabv::bench::PlanningTrial& t) {
      successes += t.success ? 1 : 0;
      const int width = 30;
      const int filled = (i + 1) * width / n;
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(width, '.');
      std::fprintf(stderr, "\r[%s] %d/%d  ok %d (%.1f %%)  last: seed %llu %s, %.0f + %.0f ms        ", bar.c_str(),
                   i + 1, n, successes, 100.0 * successes / (i + 1), static_cast<unsigned long long>(t.seed),
                   t.success ? "ok" : t.failure.c_str(), t.frontend_ms, t.backend_ms);
      std::fflush(stderr);
    };
  }
  try {
    const tabv::bench::PlanningResult r = tabv::bench::run_planning(o);
    if (!quiet) std::fprintf(stderr, "\n");
    std::printf("%s", tabv::bench::summary_table(r).c_str());
    if (!json_file.empty()) {
      std::ofstream f(json_file);
      f << tabv::bench::to_json(r).dump(2) << "\n";
      if (!f) {
        std::fprintf(stderr, "bench_planning: error: cannot write %s\n", json_file.c_str());
        return 2;
      }
    }
    if (!svg_file.empty()) {
      int k = svg_trial;
      if (k < 0) {
        k = 0;
        for (const auto& t : r.trials) {
          if (t.success) {
            k = t.index;
            break;
          }
        }
      }
      if (k >= static_cast<int>(r.trials.size())) {
        std::fprintf(stderr, "bench_planning: error: --svg-trial %d: the run has %zu trials\n", k, r.trials.size());
        return 2;
      }
      std::ofstream f(svg_file);
      f << tabv::bench::trial_svg(tabv::bench::trial_world(r, k), r.trials[static_cast<std::size_t>(k)]);
      if (!f) {
        std::fprintf(stderr, "bench_planning: error: cannot write %s\n", svg_file.c_str());
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nerror: %s\n", e.what());  // the message names bench planning
    return 2;
  }
  return 0;
}
