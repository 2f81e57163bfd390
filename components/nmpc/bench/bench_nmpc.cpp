// bench_nmpc [--json FILE] [--rate HZ] [--duration S]: the NMPC closed-loop benchmark
// (run_nmpc_benchmark); prints a summary and optionally writes the JSON.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "tabv/nmpc/benchmark.hpp"

int main(int argc, char** argv) {
  CLI::App app{"NMPC closed-loop benchmark: aerial and terrestrial lemniscate on the unified model"};
  std::string json_path;
  tabv::nmpc::BenchOptions options;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--rate", options.params.control_rate_hz, "control rate, Hz")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--duration", options.lemniscate.duration_s, "length of each run, s")
      ->check(CLI::Range(0.5, 600.0));
  app.add_option("--horizon", options.params.horizon_steps, "shooting intervals N")->check(CLI::Range(1, 200));
  CLI11_PARSE(app, argc, argv);
  try {
    const nlohmann::json result = tabv::nmpc::run_nmpc_benchmark(options);
    for (const char* name : {"aerial_lemniscate", "terrestrial_lemniscate"}) {
      const auto& s = result["scenarios"][name];
      std::printf("%-24s solve_ms median %.3f p99 %.3f max %.3f | qp_it median %.0f max %.0f | rmse %.4f m | fallback %d\n",
                  name, s["solve_ms"]["median"].get<double>(), s["solve_ms"]["p99"].get<double>(),
                  s["solve_ms"]["max"].get<double>(), s["qp_iterations"]["median"].get<double>(),
                  s["qp_iterations"]["max"].get<double>(), s["rmse_m"].get<double>(),
                  s["ticks_fallback"].get<int>());
    }
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      if (!out) {
        std::cerr << "bench_nmpc: cannot write " << json_path << "\n";
        return 1;
      }
      out << result.dump(2) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_nmpc: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
