// bench_navigation (tabv bench navigation): the paper's navigation test in simulation. Per trial a
// seeded unknown forest with a fence (the world file's forest drawn with the trial's seed), the map
// starting empty; a trial succeeds when every goal is reached with no collision and no lockstep
// timeout. Prints a table and writes the JSON of issue 13. Its graphs run in a discovery scope of
// their own (TABV_DDS_TAG, unless set): a second benchmark or a `tabv run` on the same machine and
// domain would otherwise exchange clock, cloud and odometry samples with its graph.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>

#include "tabv/bench/navigation.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

namespace {

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_navigation: autonomous navigation in seeded unknown forests (tabv bench navigation)"};
  int trials = 50;
  uint64_t seed = 1;
  std::string json_file, world, goals, graph, plant;
  double max_sim_time_s = 150.0;
  app.add_option("--trials", trials, "number of seeded worlds")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "seed of the first trial (trial i uses seed + i)");
  app.add_option("--json", json_file, "write the results as JSON");
  app.add_option("--world", world, "world file (default: the graph's, config/worlds/forest20.yaml)");
  app.add_option("--goals", goals, "goal file (default: the graph's)");
  app.add_option("--graph", graph, "navigation graph (default: config/navigation.yaml)");
  double drop = 0.0;
  app.add_option("--drop-sensor-fraction", drop,
                 "fault injection: this fraction of the depth clouds, IMU and rotor-speed samples is not published")
      ->check(CLI::Range(0.0, 0.9));
  app.add_option("--plant", plant, "simulator plant profile, ideal or realistic (default: the graph's, realistic)")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  app.add_option("--max-sim-time", max_sim_time_s, "a trial fails when its mission is not over by then, s")
      ->check(CLI::Range(1.0, 1e5));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  tabv::dds::use_own_discovery_tag("bench-navigation");
  std::vector<nlohmann::json> per_trial;
  std::vector<double> energy, speed, rtf, replans;
  std::map<std::string, int> failures;
  int successes = 0, collisions = 0;
  std::string plant_used;
  double distance = 0.0, flight = 0.0;
  try {
    for (int i = 0; i < trials; ++i) {
      tabv::bench::NavigationOptions o;
      o.graph_file = graph;
      if (!world.empty()) o.world_file = world;
      if (!goals.empty()) o.goals_file = goals;
      if (!plant.empty()) o.plant = plant;
      if (drop > 0.0) {
        for (const char* k : {"drop_cloud_fraction", "drop_imu_fraction", "drop_rotor_speed_fraction"}) {
          o.sim_params[k] = drop;
        }
      }
      o.seed = seed + static_cast<uint64_t>(i);
      o.max_sim_time_s = max_sim_time_s;
      const tabv::bench::NavigationResult r = tabv::bench::run_navigation(o);
      nlohmann::json j = tabv::bench::to_json(r);
      per_trial.push_back(j);
      plant_used = r.plant;
      successes += r.success ? 1 : 0;
      collisions += r.collisions;
      if (!r.success) {
        // Group reasons by their kind (the text before any count).
        std::string kind = r.failure;
        if (!kind.empty() && std::isdigit(static_cast<unsigned char>(kind[0]))) kind = kind.substr(kind.find(' ') + 1);
        ++failures[kind];
      }
      distance += r.distance_m;
      flight += r.flight_distance_m;
      energy.push_back(r.energy_J);
      speed.push_back(r.sim_time_s > 0 ? r.distance_m / r.sim_time_s : 0.0);
      rtf.push_back(r.real_time_factor);
      replans.push_back(r.replans);
      std::fprintf(stderr, "\r[%3d/%d] successes %d, last: seed %llu %s (%.1f s sim, %.1f s wall)%s", i + 1, trials,
                   successes, static_cast<unsigned long long>(o.seed), r.success ? "ok" : r.failure.c_str(),
                   r.sim_time_s, r.wall_time_s, "          ");
      std::fflush(stderr);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nbench_navigation: error: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "\n");
  nlohmann::json out;
  out["trials"] = trials;
  out["seed"] = seed;
  out["plant"] = plant_used;
  out["drop_sensor_fraction"] = drop;
  out["success_rate"] = static_cast<double>(successes) / trials;
  out["collisions"] = collisions;
  out["mean_speed_mps"] = mean(speed);
  out["flight_fraction"] = distance > 0 ? flight / distance : 0.0;
  out["energy_J"] = {{"mean", mean(energy)}, {"median", median(energy)}};
  out["replans"] = {{"mean", mean(replans)},
                    {"max", replans.empty() ? 0.0 : *std::max_element(replans.begin(), replans.end())}};
  out["real_time_factor"] = {{"median", median(rtf)},
                             {"min", rtf.empty() ? 0.0 : *std::min_element(rtf.begin(), rtf.end())}};
  out["failures"] = failures;
  out["per_trial"] = per_trial;
  std::printf("| metric | value |\n|---|---|\n");
  std::printf("| plant | %s |\n", plant_used.c_str());
  std::printf("| trials | %d |\n| success rate | %.1f %% (paper: real flights, no rate given) |\n", trials,
              100.0 * successes / trials);
  std::printf("| collisions | %d |\n| mean speed | %.2f m/s |\n| flight fraction | %.2f |\n", collisions, mean(speed),
              distance > 0 ? flight / distance : 0.0);
  std::printf("| energy | mean %.0f J, median %.0f J |\n| replans | mean %.1f |\n| real-time factor | median %.1f |\n",
              mean(energy), median(energy), mean(replans), median(rtf));
  for (const auto& [kind, count] : failures) std::printf("| failure: %s | %d |\n", kind.c_str(), count);
  if (!json_file.empty()) {
    std::ofstream f(json_file);
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "bench_navigation: cannot write %s\n", json_file.c_str());
      return 2;
    }
  }
  return 0;
}
