// bench_sim [--json FILE] [--world PATH] [--duration S] [--repeats N] [--seed N]
// Real-time factors of the simulator and depth frame time (issue 4; `tabv bench sim` wraps it).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "tabv/sim/bench.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Simulator benchmark: real-time factors and depth frame time"};
  tabv::sim::SimBenchOptions options;
  options.world_path = std::string(TABV_SOURCE_DIR) + "/config/worlds/forest50.yaml";
  std::string json_path;
  app.add_option("--json", json_path, "write the results to this JSON file");
  app.add_option("--world", options.world_path, "world file")->capture_default_str();
  app.add_option("--duration", options.duration_s, "simulated seconds per run")->capture_default_str();
  app.add_option("--repeats", options.repeats, "runs per figure (median kept)")->capture_default_str();
  app.add_option("--seed", options.seed, "world and noise seed")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const nlohmann::json result = tabv::sim::run_sim_benchmark(options);
    std::cout << result.dump(2) << std::endl;
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      if (!out) {
        std::cerr << "bench_sim: cannot write " << json_path << std::endl;
        return 1;
      }
      out << result.dump(2) << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_sim: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
