// Runtime benchmark (issue 2): publish-to-callback latency through the runtime for a 200-byte
// message at 1 kHz, in one process and across two; a 19,200-point cloud (230 kB) at 30 Hz for 60 s
// across two processes, counting lost samples.
//
//   build/bin/bench_runtime [--messages N] [--cloud-seconds S] [--json FILE]
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench_components.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"

extern char** environ;

namespace tabv::bench {
namespace {

using namespace std::chrono_literals;

std::string source_yaml(const std::string& mode, int64_t count, double rate_hz) {
  return "components:\n  - name: source\n    library: tabv_bench_source\n    params: {mode: " + mode +
         ", count: " + std::to_string(count) + ", rate_hz: " + std::to_string(rate_hz) + "}\n";
}
std::string sink_yaml(const std::string& mode, int64_t count) {
  return "  - name: sink\n    library: tabv_bench_sink\n    params: {mode: " + mode +
         ", count: " + std::to_string(count) + "}\n";
}

nlohmann::json stats(std::vector<double> v) {
  nlohmann::json j;
  if (v.empty()) return j;
  std::sort(v.begin(), v.end());
  auto pct = [&](double p) {
    return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
  };
  j["p50"] = pct(0.50);
  j["p90"] = pct(0.90);
  j["p99"] = pct(0.99);
  j["max"] = v.back();
  j["n"] = v.size();
  return j;
}

// Waits until the sink has `count` messages or nothing arrived for `idle`.
void wait_for(const Sink& sink, int64_t count, std::chrono::milliseconds idle) {
  int64_t last = -1;
  auto last_change = std::chrono::steady_clock::now();
  while (sink.received.load() < count) {
    std::this_thread::sleep_for(20ms);
    const int64_t now = sink.received.load();
    if (now != last) {
      last = now;
      last_change = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_change > idle) {
      break;
    }
  }
}

nlohmann::json result_of(const Sink& sink, int64_t count, const char* what) {
  nlohmann::json j;
  j["latency_us"] = stats(sink.latencies_us);
  j["sent"] = count;
  j["received"] = sink.received.load();
  j["lost"] = count - sink.received.load();
  j["out_of_order"] = sink.out_of_order.load();
  j["corrupt"] = sink.corrupt.load();
  std::fprintf(stderr, "%-34s p50 %8.1f us  p99 %8.1f us  max %8.1f us  received %lld/%lld\n", what,
               j["latency_us"].value("p50", -1.0), j["latency_us"].value("p99", -1.0),
               j["latency_us"].value("max", -1.0), static_cast<long long>(sink.received.load()),
               static_cast<long long>(count));
  return j;
}

nlohmann::json one_process(const std::string& mode, int64_t count, double rate_hz) {
  Graph g(parse_graph(source_yaml(mode, count, rate_hz) + sink_yaml(mode, count), "<bench>"), RunOptions{});
  auto* sink = static_cast<Sink*>(g.component("/sink"));
  g.start();
  wait_for(*sink, count, 3s);
  g.stop();
  return result_of(*sink, count, (mode + ", one process").c_str());
}

nlohmann::json two_processes(const std::string& mode, int64_t count, double rate_hz) {
  RunOptions options;
  options.check_unconnected = false;  // the source runs in the other process
  Graph g(parse_graph("components:\n" + sink_yaml(mode, count), "<bench>"), options);
  auto* sink = static_cast<Sink*>(g.component("/sink"));
  g.start();
  const std::string self = "/proc/self/exe";
  std::vector<std::string> args{self,     "--role-source",        mode, "--count", std::to_string(count),
                                "--rate", std::to_string(rate_hz)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw Error("cannot start the source process");
  }
  wait_for(*sink, count, 5s);
  int status = 0;
  waitpid(pid, &status, 0);
  g.stop();
  return result_of(*sink, count, (mode + ", two processes").c_str());
}

int run_source(const std::string& mode, int64_t count, double rate_hz) {
  Graph g(parse_graph(source_yaml(mode, count, rate_hz), "<bench-source>"), RunOptions{});
  g.start();
  const double expected_s = static_cast<double>(count) / rate_hz;
  std::this_thread::sleep_for(std::chrono::duration<double>(expected_s + 3.0));
  return 0;
}

}  // namespace
}  // namespace tabv::bench

int main(int argc, char** argv) {
  CLI::App app{"Runtime latency and throughput benchmark"};
  int64_t messages = 10000;
  double cloud_seconds = 60.0;
  std::string json_path, role_source;
  int64_t count = 0;
  double rate = 1000.0;
  app.add_option("--messages", messages, "200-byte messages per latency case (1 kHz)")->check(CLI::PositiveNumber);
  app.add_option("--cloud-seconds", cloud_seconds, "Duration of the 30 Hz cloud case")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "Write the results to FILE");
  app.add_option("--role-source", role_source)->group("");  // internal: the second process
  app.add_option("--count", count)->group("");
  app.add_option("--rate", rate)->group("");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!role_source.empty()) return tabv::bench::run_source(role_source, count, rate);
    tabv::dds::use_own_discovery_tag("bench");
    nlohmann::json j;
    j["message_bytes"] = 200;
    j["rate_hz"] = 1000;
    j["one_process"] = tabv::bench::one_process("ping", messages, 1000.0);
    j["two_processes"] = tabv::bench::two_processes("ping", messages, 1000.0);
    const auto clouds = static_cast<int64_t>(cloud_seconds * 30.0);
    j["cloud_two_processes"] = tabv::bench::two_processes("cloud", clouds, 30.0);
    j["cloud_two_processes"]["points"] = 19200;
    j["cloud_two_processes"]["bytes"] = 19200 * 12;
    j["cloud_two_processes"]["duration_s"] = cloud_seconds;
    if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
    std::printf("%s\n", j.dump(2).c_str());
    const bool goal = j["one_process"]["latency_us"].value("p50", 1e9) <= 100.0 &&
                      j["cloud_two_processes"]["lost"].get<int64_t>() == 0 &&
                      j["one_process"]["lost"].get<int64_t>() == 0 && j["two_processes"]["lost"].get<int64_t>() == 0;
    std::fprintf(stderr, "goal (one-process p50 <= 100 us, nothing lost): %s\n", goal ? "met" : "NOT met");
    return goal ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_runtime: error: %s\n", e.what());
    return 2;
  }
}
