// `tabv topic …` and `tabv node list` against a graph running in another process (`tabv run`), as
// a user would use them.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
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

/// A graph (`graph` written to a file) run by `tabv run` for the whole test suite of this process.
class LiveGraph {
 public:
  LiveGraph(const std::string& name, const std::string& graph, std::vector<std::string> run_args = {}) {
    isolate_dds();
    path_ = "/tmp/tabv_" + name + "_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(path_) << graph;
    std::vector<std::string> args{TABV_EXE, "run", path_, "--duration", "60"};
    args.insert(args.end(), run_args.begin(), run_args.end());
    run_ = std::make_unique<Process>(args);
  }
  ~LiveGraph() {
    run_->signal(SIGINT);
    run_->wait(5s);
    run_.reset();
    std::remove(path_.c_str());
  }
  LiveGraph(const LiveGraph&) = delete;
  LiveGraph& operator=(const LiveGraph&) = delete;
  Process& process() { return *run_; }

 private:
  std::string path_;
  std::unique_ptr<Process> run_;
};

// The ping graph with the talker at 100 Hz, running for the whole test suite of this process.
class CliLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    graph_ = new LiveGraph("cli_live",
                           "components:\n"
                           "  - {name: talker, library: tabv_example_talker, params: {rate_hz: 100, text: hi, "
                           "samples: 20}}\n"
                           "  - {name: listener, library: tabv_example_listener, params: {log_each: false}}\n");
  }
  static void TearDownTestSuite() { delete graph_; }
  static LiveGraph* graph_;
};
LiveGraph* CliLive::graph_ = nullptr;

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

TEST_F(CliLive, NodeInfoShowsEachComponentsTopics) {
  // The graph file above is the reference: the talker publishes /ping, the listener subscribes
  // to it; each publishes its params.
  const ProcessResult talker = tabv({"node", "info", "/talker", "--wait", "1.5"});
  EXPECT_EQ(talker.code, 0) << talker.out;
  EXPECT_EQ(talker.out,
            "/talker\n  Subscribers:\n  Publishers:\n    /ping: tabv::msgs::Ping\n"
            "    /talker/params: tabv::msgs::ParamList\n");
  const ProcessResult listener = tabv({"node", "info", "listener", "--wait", "1.5"});
  EXPECT_EQ(listener.code, 0) << listener.out;
  EXPECT_EQ(listener.out,
            "/listener\n  Subscribers:\n    /ping: tabv::msgs::Ping\n  Publishers:\n"
            "    /listener/params: tabv::msgs::ParamList\n");
}

TEST_F(CliLive, ParamListAndGetShowTheDeclaredParams) {
  // The reference: TalkerParams in components/examples/talker/component.cpp (defaults, units,
  // ranges, docs) and the graph file's params above.
  const ProcessResult list = tabv({"param", "list", "/talker", "--wait", "3"});
  EXPECT_EQ(list.code, 0) << list.out;
  EXPECT_EQ(list.out,
            "/talker:\n"
            "  rate_hz: 100 Hz  (double, [0.01, 10000.0], graph file)  publish rate\n"
            "  text: hi  (string, graph file)  text sent with each message\n"
            "  samples: 20  (int, [0.0, 1000000.0], graph file)  length of the samples sequence\n"
            "  frame_id: world  (string, default)  header frame id\n");
  const ProcessResult get = tabv({"param", "get", "talker", "frame_id", "--wait", "3"});
  EXPECT_EQ(get.code, 0) << get.out;
  EXPECT_EQ(get.out, "value: world\ntype: string\nunit: \nrange: \nsource: default\ndoc: header frame id\n");
  const ProcessResult listener = tabv({"param", "get", "/listener", "log_each", "--wait", "3"});
  EXPECT_EQ(listener.code, 0) << listener.out;
  EXPECT_EQ(listener.out.substr(0, listener.out.find('\n')), "value: false") << listener.out;

  const ProcessResult unknown = tabv({"param", "get", "/talker", "rate", "--wait", "3"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.out,
            "tabv param get: node '/talker' has no param 'rate' (params: rate_hz, text, samples, frame_id)\n");
}

TEST_F(CliLive, UnknownTopicExitsTwoWithAMessage) {
  ProcessResult r = tabv({"topic", "echo", "/nope", "--once", "--wait", "0.5"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no publisher of '/nope'"), std::string::npos) << r.out;
}

// The listener alone (it logs each message and checks it against the talker's content rule):
// what `topic pub` writes is what it receives.
class CliPub : public ::testing::Test {
 protected:
  // --only: a part of a graph, whose input another process publishes (here: topic pub).
  static void SetUpTestSuite() {
    graph_ = new LiveGraph("cli_pub",
                           "components:\n"
                           "  - {name: listener, library: tabv_example_listener, params: {log_each: true}}\n",
                           {"--only", "listener"});
  }
  static void TearDownTestSuite() { delete graph_; }
  static LiveGraph* graph_;
};
LiveGraph* CliPub::graph_ = nullptr;

TEST_F(CliPub, PubChangesWhatTheListenerReceives) {
  // The type comes from the listener's subscription (no publisher of /ping runs).
  const ProcessResult ok = tabv({"topic", "pub", "/ping", "{seq: 7, position: {x: 7, y: 14, z: 21}, text: 'pub 7'}",
                                 "--times", "2", "--rate", "10", "--wait", "5"});
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(graph_->process().wait_for_output("received seq=7 text='pub 7' position=(7, 14, 21) samples=0 ok", 10s))
      << graph_->process().output();
  // Content against the listener's rule (position = (n, 2n, 3n)): it says so.
  const ProcessResult bad =
      tabv({"topic", "pub", "ping", "{seq: 8, position: {x: 1}, text: 'x 8'}", "--once", "--wait", "5"});
  EXPECT_EQ(bad.code, 0) << bad.out;
  EXPECT_TRUE(graph_->process().wait_for_output("content mismatch in message seq=8", 10s))
      << graph_->process().output();
}

}  // namespace
}  // namespace tabv::test
