// Ctrl-C and `tabv run`: a signal while the graph loads (a constructor that hangs) ends it at once,
// and so does a second signal while a stop hangs; a first signal during the run stops it cleanly.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>

#include "process.hpp"

namespace tabv::test {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

std::string hang_graph(const std::string& hang_in) {
  const std::string path = "/tmp/tabv_test_hang_" + std::to_string(getpid()) + "_" + hang_in + ".yaml";
  std::ofstream(path) << "components:\n  - name: hang\n    library: tabv_test_hang\n    params: {hang_in: " << hang_in
                      << "}\n";
  return path;
}

TEST(RunSignals, SigintEndsAHungConstructor) {
  isolate_dds();
  const std::string graph = hang_graph("constructor");
  Process p({TABV_EXE, "run", graph});
  ASSERT_TRUE(p.wait_for_output("hang: hanging in the constructor", seconds(20))) << p.output();
  p.signal(SIGINT);
  ASSERT_TRUE(p.wait(seconds(5))) << "SIGINT did not end a run whose constructor hangs:\n" << p.output();
  EXPECT_EQ(p.exit_code(), 128 + SIGINT) << p.output();
  EXPECT_NE(p.output().find("tabv run: stopped at once"), std::string::npos) << p.output();
  std::remove(graph.c_str());
}

TEST(RunSignals, SecondSigintEndsAHungStop) {
  isolate_dds();
  const std::string graph = hang_graph("timer");
  Process p({TABV_EXE, "run", graph});
  ASSERT_TRUE(p.wait_for_output("hang: hanging in the timer", seconds(20))) << p.output();
  p.signal(SIGINT);
  // The first asks the graph to stop, which waits for the callback that never returns.
  EXPECT_FALSE(p.wait(milliseconds(500), false)) << "the stop cannot finish, yet the run ended:\n" << p.output();
  p.signal(SIGINT);
  ASSERT_TRUE(p.wait(seconds(5))) << "a second SIGINT did not end the run:\n" << p.output();
  EXPECT_EQ(p.exit_code(), 128 + SIGINT) << p.output();
  EXPECT_NE(p.output().find("tabv run: stopped at once (a second signal"), std::string::npos) << p.output();
  std::remove(graph.c_str());
}

TEST(RunSignals, FirstSigintStopsARunCleanly) {
  isolate_dds();
  Process p({TABV_EXE, "run", std::string(TABV_SOURCE_DIR) + "/config/examples/ping.yaml"});
  ASSERT_TRUE(p.wait_for_output("tabv run: 2 component(s)", seconds(20))) << p.output();
  p.signal(SIGINT);
  ASSERT_TRUE(p.wait(seconds(10))) << p.output();
  EXPECT_EQ(p.exit_code(), 0) << p.output();
  EXPECT_NE(p.output().find("tabv run: stopped (SIGINT)"), std::string::npos) << p.output();
}

}  // namespace
}  // namespace tabv::test
