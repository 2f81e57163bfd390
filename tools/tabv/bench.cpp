#include "bench.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tabv/runtime/error.hpp"

namespace tabv::cli {

namespace {
struct BenchInfo {
  const char* name;
  const char* what;
};
constexpr BenchInfo kBenches[] = {
    {"runtime", "publish-to-callback latency and cloud throughput through the runtime (issue 2)"},
    {"model", "flatness evaluation and RK4 step with Jacobians (issue 3)"},
    {"sim", "simulator real-time factor and depth-frame time (issue 4)"},
    {"nmpc", "NMPC closed loop on the model: solve time, QP iterations, RMSE (issue 5)"},
    {"indi", "one INDI step (issue 6)"},
    {"control", "the paper's control benchmarks in full simulation (issue 7)"},
    {"planning", "the paper's planning benchmark"},
    {"mapping", "point cloud to occupancy to ESDF"},
    {"navigation", "autonomous navigation in seeded unknown forests (the whole graph)"},
};

[[noreturn]] void exec_bench(const std::string& name, const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path program = exe.parent_path() / ("bench_" + name);
  if (ec || !std::filesystem::exists(program)) {
    throw Error("tabv bench " + name + ": the benchmark program '" + program.string() +
                "' is not built (that part of the stack is missing or was not built)");
  }
  std::vector<std::string> all{program.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(program.c_str(), argv.data());
  throw Error("tabv bench " + name + ": cannot run '" + program.string() + "': " + std::strerror(errno));
}
}  // namespace

void register_bench_command(CLI::App& app, int* exit_code) {
  CLI::App* bench = app.add_subcommand("bench", "Run a benchmark (arguments after the name go to it; try --help)");
  bench->require_subcommand(1);
  for (const auto& b : kBenches) {
    CLI::App* sub = bench->add_subcommand(b.name, b.what);
    sub->prefix_command();  // everything after the name is passed through, --help included
    sub->set_help_flag();
    const std::string name = b.name;
    sub->callback([sub, name, exit_code] {
      *exit_code = 0;
      exec_bench(name, sub->remaining());
    });
  }
}

}  // namespace tabv::cli
