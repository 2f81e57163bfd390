// `tabv topic …` and `tabv node list` against a graph running in another process (`tabv run`), as
// a user would use them.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

ProcessResult tabv(const std::vector<std::string>& args) {
  std::vector<std::string> all{TABV_EXE};
  all.insert(all.end(), args.begin(), args.end());
  ProcessResult r = run_process(all, 30s);
  EXPECT_FALSE(r.hung) << "tabv hung";
  return r;
}

// The ping graph with the talker at 100 Hz, running for the whole test suite of this process.
class CliLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    isolate_dds();
    graph_path_ = "/tmp/tabv_cli_live_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(graph_path_) << "components:\n"
                                  "  - {name: talker, library: tabv_example_talker, params: {rate_hz: 100, text: hi, "
                                  "samples: 20}}\n"
                                  "  - {name: listener, library: tabv_example_listener, params: {log_each: false}}\n";
    run_ = new Process({TABV_EXE, "run", graph_path_, "--duration", "60"});
  }
  static void TearDownTestSuite() {
    run_->signal(SIGINT);
    run_->wait(5s);
    delete run_;
    std::remove(graph_path_.c_str());
  }
  static Process* run_;
  static std::string graph_path_;
};
Process* CliLive::run_ = nullptr;
std::string CliLive::graph_path_;

TEST_F(CliLive, TopicListShowsTopicsWithTypes) {
  ProcessResult r = tabv({"topic", "list", "-t", "--wait", "1.5"});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("/ping [tabv::msgs::Ping]"), std::string::npos) << r.out;
}

TEST_F(CliLive, EchoOncePrintsFieldNamesAndValues) {
  ProcessResult r = tabv({"topic", "echo", "/ping", "--once", "--timeout", "10"});
  ASSERT_EQ(r.code, 0) << r.out;
  // The talker's content rule for message n: position (n, 2n, 3n), samples[k] = n + 0.5 k, text "hi n".
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(seq: (\d+))"))) << r.out;
  const long n = std::stol(m[1]);
  auto num = [](double v) {
    std::ostringstream os;
    os << v;
    std::string s = os.str();
    return s.find('.') == std::string::npos && s.find('e') == std::string::npos ? s + ".0" : s;
  };
  EXPECT_NE(r.out.find("header:\n  stamp_ns: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  frame_id: 'world'\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("position:\n  x: " + num(n) + "\n  y: " + num(2 * n) + "\n  z: " + num(3 * n) + "\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("samples: [" + num(n) + ", " + num(n + 0.5) + ", "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(20 total)"), std::string::npos) << "a long sequence is abbreviated:\n" << r.out;
  EXPECT_NE(r.out.find("text: 'hi " + std::to_string(n) + "'\n---"), std::string::npos) << r.out;
}

TEST_F(CliLive, HzReportsTheRateWithinTenPercent) {
  ProcessResult r = tabv({"topic", "hz", "/ping", "--duration", "3"});
  ASSERT_EQ(r.code, 0) << r.out;
  std::string last;
  const std::regex rate(R"(average rate: ([0-9.]+))");
  for (std::sregex_iterator it(r.out.begin(), r.out.end(), rate), end; it != end; ++it) {
    last = (*it)[1];
  }
  ASSERT_FALSE(last.empty()) << r.out;
  EXPECT_NEAR(std::stod(last), 100.0, 10.0) << r.out;
}

TEST_F(CliLive, InfoVerboseNamesThePublishingComponent) {
  ProcessResult r = tabv({"topic", "info", "/ping", "-v", "--wait", "1.5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Type: tabv::msgs::Ping"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Publisher count: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Subscription count: 1"), std::string::npos) << r.out;
  const auto pub = r.out.find("Endpoint type: PUBLISHER");
  ASSERT_NE(pub, std::string::npos) << r.out;
  // The node name precedes its endpoint type in the ros2 layout.
  const auto node = r.out.rfind("Node name: talker\nNode namespace: /\n", pub);
  EXPECT_NE(node, std::string::npos) << r.out;
}

TEST_F(CliLive, NodeListShowsTheComponents) {
  ProcessResult r = tabv({"node", "list", "--wait", "1.5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("/talker\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/listener\n"), std::string::npos) << r.out;
}

TEST_F(CliLive, UnknownTopicExitsOneWithAMessage) {
  ProcessResult r = tabv({"topic", "echo", "/nope", "--once", "--wait", "0.5"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no publisher of '/nope'"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tabv::test
