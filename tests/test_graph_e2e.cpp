// config/examples/ping.yaml run with `tabv run`, in one process and split over two, and shutdown.
#include <gtest/gtest.h>

#include <regex>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;
const std::string kPing = std::string(TABV_SOURCE_DIR) + "/config/examples/ping.yaml";

// Every "received seq=N text='hello N' position=(N, 2N, 3N) samples=4 ok" line is a message that
// arrived intact (the listener checks the content rule); returns how many distinct seq arrived.
int intact_messages(const std::string& out) {
  std::regex re(R"(received seq=(\d+) text='hello (\d+)' position=\((\d+), (\d+), (\d+)\) samples=4 ok)");
  int n = 0;
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) {
    const long seq = std::stol((*it)[1]);
    EXPECT_EQ(std::stol((*it)[2]), seq);
    EXPECT_EQ(std::stol((*it)[3]), seq);
    EXPECT_EQ(std::stol((*it)[4]), 2 * seq);
    EXPECT_EQ(std::stol((*it)[5]), 3 * seq);
    ++n;
  }
  return n;
}

TEST(PingGraph, OneProcess) {
  isolate_dds();
  Process run({TABV_EXE, "run", kPing, "--duration", "2"});
  ASSERT_TRUE(run.wait(20s));
  const std::string out = run.output();
  EXPECT_EQ(run.exit_code(), 0) << out;
  EXPECT_GE(intact_messages(out), 12) << out;  // 10 Hz for 2 s
  EXPECT_EQ(count_lines_with(out, "content mismatch"), 0) << out;
}

TEST(PingGraph, SplitOverTwoProcesses) {
  isolate_dds();
  Process sub({TABV_EXE, "run", kPing, "--only", "subscriber", "--duration", "4"});
  Process pub({TABV_EXE, "run", kPing, "--only", "publisher", "--duration", "3"});
  ASSERT_TRUE(pub.wait(20s));
  ASSERT_TRUE(sub.wait(20s));
  EXPECT_EQ(pub.exit_code(), 0) << pub.output();
  EXPECT_EQ(sub.exit_code(), 0) << sub.output();
  const std::string out = sub.output();
  EXPECT_EQ(count_lines_with(out, "[/talker]"), 0) << "the talker must not run in the subscriber process";
  EXPECT_GE(intact_messages(out), 15) << out;
  EXPECT_EQ(count_lines_with(out, "content mismatch"), 0) << out;
}

void expect_stops_quickly(int sig) {
  isolate_dds();
  Process run({TABV_EXE, "run", kPing});
  // Wait until it is running (the listener has received something), then signal.
  const auto until = std::chrono::steady_clock::now() + 15s;
  while (intact_messages(run.output()) < 2 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(20ms);
  ASSERT_GE(intact_messages(run.output()), 2) << run.output();
  const auto t0 = std::chrono::steady_clock::now();
  run.signal(sig);
  ASSERT_TRUE(run.wait(5s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_EQ(run.exit_code(), 0) << run.output();
  EXPECT_EQ(count_lines_with(run.output(), sig == SIGINT ? "stopped (SIGINT)" : "stopped (SIGTERM)"), 1);
}

TEST(PingGraph, SigintStopsWithinOneSecond) { expect_stops_quickly(SIGINT); }
TEST(PingGraph, SigtermStopsWithinOneSecond) { expect_stops_quickly(SIGTERM); }

}  // namespace
}  // namespace tabv::test
