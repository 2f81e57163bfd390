// A lockstep timeout is an error of the run: `tabv run` stops, names it and exits with status 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "process.hpp"

namespace tabv::test {
namespace {

TEST(RunLockstep, ATimeoutFailsTheRun) {
  isolate_dds();
  // The simulator in lockstep with no controller (--only: the others are not run): after its startup
  // wait it gets no answer to its first tick.
  const std::string graph = "/tmp/tabv_test_lockstep_" + std::to_string(getpid()) + ".yaml";
  const std::string json = graph + ".json";
  std::ofstream(graph) << "clock: sim\ncomponents:\n  - name: sim\n    library: tabv_sim_component\n"
                          "    params: {startup_wait_s: 0.05, lockstep_timeout_s: 0.05}\n";
  const ProcessResult r = run_process({TABV_EXE, "run", graph, "--only", "sim", "--duration", "5", "--json", json},
                                      std::chrono::seconds(60));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("tabv run: stopped (run failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tabv run: error: /sim: lockstep timeout: no answer for tick "), std::string::npos) << r.out;
  std::ifstream in(json);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("\"stop_reason\": \"run failed\""), std::string::npos) << text;
  EXPECT_NE(text.find("/sim: lockstep timeout"), std::string::npos) << text;
  std::remove(graph.c_str());
  std::remove(json.c_str());
}

}  // namespace
}  // namespace tabv::test
