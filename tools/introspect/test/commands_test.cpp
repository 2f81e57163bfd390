// The introspection commands end to end: real tabv messages published with the raw Cyclone C API
// (participants and endpoints named and marked like the runtime's components), the commands run
// through CLI11 as `tabv` would run them, output captured and compared with the exact text.
//
// Isolation: one domain id and one discovery tag per test process (ctest runs each test in its own
// process), so concurrent test processes never see each other; topic names differ per test, so
// tests of one process do not either. Discovery under load is slow at times: list-like commands
// are retried a bounded number of times, streaming commands get generous (bounded) timeouts.
#include "tabv/introspect/commands.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include "tabv/testing/dds_isolation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "everything_sample.hpp"
#include "run_commands.hpp"
#include "tabv/msgs.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

extern char** environ;

namespace tabv::introspect {
namespace {

/// Runs the command up to `attempts` times until `done(result)` holds; returns the last result.
Result run_until(const std::vector<std::string>& args, const std::function<bool(const Result&)>& done,
                 int attempts = 4) {
  Result r;
  for (int i = 0; i < attempts; ++i) {
    r = run(args);
    if (done(r)) break;
    std::printf("attempt %d not yet as expected (code %d):\n%s%s", i + 1, r.code, r.out.c_str(), r.err.c_str());
  }
  return r;
}

/// A child process (the separate-process publisher), ended with SIGTERM at scope exit.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = 0;
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  bool started() const { return pid_ > 0; }
  /// Ends the child; its wait status.
  int stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, &status_, 0);
      pid_ = 0;
    }
    return status_;
  }

 private:
  pid_t pid_ = 0;
  int status_ = -1;
};

/// The lines of `text`.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The numbers after `prefix` at the start of lines ("average rate: " -> each report's rate).
std::vector<double> values_after(const std::string& text, const std::string& prefix) {
  std::vector<double> out;
  for (const std::string& line : lines_of(text)) {
    if (line.rfind(prefix, 0) == 0) out.push_back(std::atof(line.c_str() + prefix.size()));
  }
  return out;
}

dds_domainid_t g_domain = 0;
dds_entity_t g_observer = 0;

class CommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_domain = static_cast<dds_domainid_t>(tabv::testing::isolate_dds());
    tabv::dds::ensure_domain(g_domain);
    // Keep one participant for the whole process: Cyclone 0.10 drops the disposal of a remote
    // participant that arrives while the process has no participant at all (between two tool
    // runs), so a stopped remote publisher would linger until its lease (3 s in tabv's default configuration) expires.
    g_observer = dds_create_participant(g_domain, nullptr, nullptr);
    ASSERT_GT(g_observer, 0) << dds_strretcode(g_observer);
  }

  static void TearDownTestSuite() { dds_delete(g_observer); }

  void TearDown() override {
    stop_publishing();
    for (dds_entity_t pp : participants_) dds_delete(pp);
  }

  /// A participant marked as a component (or with another marker), named like the runtime does.
  dds_entity_t participant(const std::string& name, const char* user_data = tabv::dds::kUserDataComponent) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, name.c_str());
    if (user_data != nullptr) dds_qset_userdata(qos, user_data, std::strlen(user_data));
    const dds_entity_t pp = dds_create_participant(g_domain, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(pp, 0) << dds_strretcode(pp);
    participants_.push_back(pp);
    return pp;
  }

  /// Endpoint QoS with the runtime's naming: entity name "<component>/<port>", user data
  /// "node=<component>;".
  static dds_qos_t* endpoint_qos(const std::string& component, const std::string& port,
                                 dds_reliability_kind_t reliability, dds_durability_kind_t durability, int32_t depth) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, reliability, DDS_MSECS(100));
    dds_qset_durability(qos, durability);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
    dds_qset_entity_name(qos, (component + "/" + port).c_str());
    const std::string ud = "node=" + component + ";";
    dds_qset_userdata(qos, ud.data(), ud.size());
    return qos;
  }

  static dds_entity_t writer(dds_entity_t pp, const dds_topic_descriptor_t* desc, const std::string& topic,
                             const std::string& component, const std::string& port,
                             dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE, int32_t depth = 10) {
    const dds_entity_t tp = dds_create_topic(pp, desc, tabv::dds::to_dds_topic_name(topic).c_str(), nullptr, nullptr);
    EXPECT_GT(tp, 0) << dds_strretcode(tp);
    dds_qos_t* qos = endpoint_qos(component, port, DDS_RELIABILITY_RELIABLE, durability, depth);
    const dds_entity_t wr = dds_create_writer(pp, tp, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(wr, 0) << dds_strretcode(wr);
    return wr;
  }

  static dds_entity_t reader(dds_entity_t pp, const dds_topic_descriptor_t* desc, const std::string& topic,
                             const std::string& component, const std::string& port) {
    const dds_entity_t tp = dds_create_topic(pp, desc, tabv::dds::to_dds_topic_name(topic).c_str(), nullptr, nullptr);
    EXPECT_GT(tp, 0) << dds_strretcode(tp);
    dds_qos_t* qos = endpoint_qos(component, port, DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 1);
    const dds_entity_t rd = dds_create_reader(pp, tp, qos, nullptr);
    dds_delete_qos(qos);
    EXPECT_GT(rd, 0) << dds_strretcode(rd);
    return rd;
  }

  /// Writes `sample` with `wr` every `period` on a background thread until the test ends.
  void publish_periodically(dds_entity_t wr, const void* sample, std::chrono::microseconds period) {
    stop_ = false;
    publisher_ = std::thread([this, wr, sample, period] {
      auto next = std::chrono::steady_clock::now();
      while (!stop_) {
        dds_write(wr, sample);
        next += period;
        std::this_thread::sleep_until(next);
      }
    });
  }

  void stop_publishing() {
    stop_ = true;
    if (publisher_.joinable()) publisher_.join();
  }

  static std::string domain_arg() { return std::to_string(g_domain); }

 private:
  std::vector<dds_entity_t> participants_;
  std::thread publisher_;
  std::atomic<bool> stop_{false};
};

/// A Ping with every kind of member the message has; the same content on every write.
struct PingSample {
  double samples[3] = {0.5, 1.0, 2.5};
  tabv_msgs_Ping msg{};
  PingSample() {
    msg.header.stamp_ns = 1234567890123;
    msg.header.frame_id = const_cast<char*>("world");
    msg.seq = 42;
    msg.position = {1.5, -2.0, 0.25};
    msg.samples._length = msg.samples._maximum = 3;
    msg.samples._buffer = samples;
    msg.text = const_cast<char*>("hello");
  }
};

const char* const kPingText =
    "header:\n"
    "  stamp_ns: 1234567890123\n"
    "  frame_id: 'world'\n"
    "seq: 42\n"
    "position:\n"
    "  x: 1.5\n"
    "  y: -2.0\n"
    "  z: 0.25\n"
    "samples: [0.5, 1.0, 2.5]\n"
    "text: 'hello'\n"
    "---\n";

TEST_F(CommandsTest, EchoOncePrintsPing) {
  const dds_entity_t pp = participant("/talker");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/echo_ping", "/talker", "ping");
  PingSample ping;
  publish_periodically(wr, &ping.msg, std::chrono::milliseconds(20));

  const Result r = run({"topic", "echo", "/echo_ping", "--once", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kPingText);
  EXPECT_EQ(r.err, "");
}

TEST_F(CommandsTest, EchoCountPrintsThatManySamples) {
  const dds_entity_t pp = participant("/talker");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/echo_count", "/talker", "ping");
  PingSample ping;
  publish_periodically(wr, &ping.msg, std::chrono::milliseconds(10));

  // The topic name without its leading slash names the same tabv topic.
  const Result r = run({"topic", "echo", "echo_count", "--count", "3", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, std::string(kPingText) + kPingText + kPingText);
}

TEST_F(CommandsTest, EchoLatchedOdometryShowsEnumLiteral) {
  // Transient-local writer, written once before the tool starts: the tool must mirror the
  // durability to get the sample at all.
  const dds_entity_t pp = participant("/state_estimator");
  const dds_entity_t wr =
      writer(pp, &tabv_msgs_Odometry_desc, "/echo_odom", "/state_estimator", "odom", DDS_DURABILITY_TRANSIENT_LOCAL, 1);
  tabv_msgs_Odometry odom{};
  odom.header.stamp_ns = 5;
  odom.header.frame_id = const_cast<char*>("world");
  odom.p_W = {1.0, 2.0, 3.0};
  odom.q_WB = {1.0, 0.0, 0.0, 0.0};
  odom.v_W = {0.5, 0.0, -0.5};
  odom.w_B = {0.0, 0.0, 0.125};
  odom.mode = tabv_msgs_MODE_AERIAL;
  ASSERT_EQ(dds_write(wr, &odom), DDS_RETCODE_OK);

  const Result r = run({"topic", "echo", "/echo_odom", "--once", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "header:\n"
            "  stamp_ns: 5\n"
            "  frame_id: 'world'\n"
            "p_W:\n"
            "  x: 1.0\n"
            "  y: 2.0\n"
            "  z: 3.0\n"
            "q_WB:\n"
            "  w: 1.0\n"
            "  x: 0.0\n"
            "  y: 0.0\n"
            "  z: 0.0\n"
            "v_W:\n"
            "  x: 0.5\n"
            "  y: 0.0\n"
            "  z: -0.5\n"
            "w_B:\n"
            "  x: 0.0\n"
            "  y: 0.0\n"
            "  z: 0.125\n"
            "mode: MODE_AERIAL\n"
            "---\n");
}

TEST_F(CommandsTest, EchoAbbreviatesLongSequence) {
  const dds_entity_t pp = participant("/lidar");
  const dds_entity_t wr = writer(pp, &tabv_msgs_PointCloud_desc, "/echo_cloud", "/lidar", "cloud");
  std::vector<float> xyz(3 * 2000);
  for (std::size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<float>(i);
  tabv_msgs_PointCloud cloud{};
  cloud.header.frame_id = const_cast<char*>("lidar");
  cloud.width = 2000;
  cloud.height = 1;
  cloud.xyz._length = cloud.xyz._maximum = static_cast<uint32_t>(xyz.size());
  cloud.xyz._buffer = xyz.data();
  publish_periodically(wr, &cloud, std::chrono::milliseconds(50));

  const Result r = run({"topic", "echo", "/echo_cloud", "--once", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "header:\n"
            "  stamp_ns: 0\n"
            "  frame_id: 'lidar'\n"
            "width: 2000\n"
            "height: 1\n"
            "xyz: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, ... (6000 total)]\n"
            "---\n");
}

TEST_F(CommandsTest, EchoTrajectorySequenceOfStructs) {
  const dds_entity_t pp = participant("/planner");
  const dds_entity_t wr =
      writer(pp, &tabv_msgs_Trajectory_desc, "/echo_traj", "/planner", "trajectory", DDS_DURABILITY_TRANSIENT_LOCAL, 1);
  tabv_msgs_TrajectoryPiece piece{};
  piece.duration_s = 2.0;
  for (int k = 0; k < 6; ++k) piece.coeffs[k] = {1.0 * k, 0.0, 0.0};
  piece.mode = tabv_msgs_MODE_TERRESTRIAL;
  piece.direction = -1;
  tabv_msgs_Trajectory traj{};
  traj.header.frame_id = const_cast<char*>("world");
  traj.id = 7;
  traj.pieces._length = traj.pieces._maximum = 1;
  traj.pieces._buffer = &piece;
  traj.yaw_policy = tabv_msgs_YAW_ALONG_VELOCITY;
  ASSERT_EQ(dds_write(wr, &traj), DDS_RETCODE_OK);

  const Result r =
      run({"topic", "echo", "/echo_traj", "--once", "--wait", "5", "--timeout", "5", "--max-elements", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "header:\n"
            "  stamp_ns: 0\n"
            "  frame_id: 'world'\n"
            "id: 7\n"
            "start_time_ns: 0\n"
            "pieces:\n"
            "- duration_s: 2.0\n"
            "  coeffs:\n"
            "  - x: 0.0\n"
            "    y: 0.0\n"
            "    z: 0.0\n"
            "  - x: 1.0\n"
            "    y: 0.0\n"
            "    z: 0.0\n"
            "  - ... (6 total)\n"
            "  mode: MODE_TERRESTRIAL\n"
            "  direction: -1\n"
            "yaw_policy: YAW_ALONG_VELOCITY\n"
            "yaw_rad: 0.0\n"
            "---\n");
}

TEST_F(CommandsTest, EchoEveryConstructThroughRunTimeDescriptor) {
  // The descriptor the tool prints with is built by Cyclone from the discovered type information;
  // it must lay out appendable, mutable, derived and optional members as idlc does.
  const dds_entity_t pp = participant("/everything");
  const dds_entity_t wr = writer(pp, &printer_test_Everything_desc, "/echo_everything", "/everything", "out",
                                 DDS_DURABILITY_TRANSIENT_LOCAL, 1);
  test::EverythingSample sample;
  ASSERT_EQ(dds_write(wr, &sample.msg), DDS_RETCODE_OK);

  const Result r = run({"topic", "echo", "/echo_everything", "--once", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, std::string(test::kEverythingText) + "---\n");
}

TEST_F(CommandsTest, EchoFallsBackToRawPrintForUnions) {
  const dds_entity_t pp = participant("/chooser");
  const dds_entity_t wr =
      writer(pp, &printer_test_WithUnion_desc, "/echo_union", "/chooser", "out", DDS_DURABILITY_TRANSIENT_LOCAL, 1);
  printer_test_WithUnion msg{};
  msg.id = 5;
  msg.choice._d = 2;
  msg.choice._u.word = const_cast<char*>("hi");
  ASSERT_EQ(dds_write(wr, &msg), DDS_RETCODE_OK);

  const Result r = run({"topic", "echo", "/echo_union", "--once", "--wait", "5", "--timeout", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  // Cyclone's format, without member names: the values and the separator.
  EXPECT_NE(r.out.find('5'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"hi\""), std::string::npos) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 5), "\n---\n") << r.out;
  EXPECT_EQ(r.err,
            "tabv topic echo: printer_test::WithUnion.choice: unions are not supported; printing samples in "
            "Cyclone's raw format\n");
}

TEST_F(CommandsTest, EchoFromAnotherProcess) {
  // The publisher runs in its own process: its endpoint announces XTypes type information and the
  // tool resolves the type with a type lookup request, as against a real graph.
  const std::string topic = "/remote_ping";
  Child publisher({TABV_INTROSPECT_TEST_PUBLISHER, topic, "50", "20"});
  ASSERT_TRUE(publisher.started());

  const Result r = run({"topic", "echo", topic, "--once", "--wait", "6", "--timeout", "3"});
  const int status = publisher.stop();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "header:\n"
            "  stamp_ns: 77\n"
            "  frame_id: 'remote'\n"
            "seq: 9\n"
            "position:\n"
            "  x: 1.0\n"
            "  y: 2.0\n"
            "  z: 3.0\n"
            "samples: [0.5, 1.5, 2.5]\n"
            "text: 'from another process'\n"
            "---\n");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "publisher status " << status;
}

TEST_F(CommandsTest, ListShowsTopicsWithTypesButNotToolEndpoints) {
  const dds_entity_t talker = participant("/talker");
  writer(talker, &tabv_msgs_Ping_desc, "/list_ping", "/talker", "ping");
  const dds_entity_t listener = participant("/listener");
  reader(listener, &tabv_msgs_Odometry_desc, "/list_odom", "/listener", "odom");
  // Another tool's endpoint must not show up.
  const dds_entity_t tool = participant("tabv topic echo", tabv::dds::kUserDataTool);
  reader(tool, &tabv_msgs_Ping_desc, "/list_tool_only", "tabv topic echo", "echo");

  const std::string expected = "/list_odom [tabv::msgs::Odometry]\n/list_ping [tabv::msgs::Ping]\n";
  const Result r =
      run_until({"topic", "list", "-t", "--wait", "1"}, [&](const Result& x) { return x.out == expected; });
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, expected);

  const Result plain = run_until({"topic", "list", "--domain", domain_arg(), "--wait", "1"},
                                 [](const Result& x) { return x.out == "/list_odom\n/list_ping\n"; });
  EXPECT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.out, "/list_odom\n/list_ping\n");
}

TEST_F(CommandsTest, HzReportsTheRateOfA100HzPublisher) {
  const dds_entity_t pp = participant("/talker");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/hz_ping", "/talker", "ping");
  PingSample ping;
  publish_periodically(wr, &ping.msg, std::chrono::milliseconds(10));

  const Result r = run({"topic", "hz", "/hz_ping", "--wait", "5", "--duration", "3.2"});
  EXPECT_EQ(r.code, 0) << r.err;
  // Three reports, one per second, in the ros2 format; the last one covers ~3 s of messages.
  std::vector<double> rates;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("average rate: ", 0) == 0) {
      rates.push_back(std::atof(line.c_str() + 14));
      std::string stats;
      ASSERT_TRUE(std::getline(lines, stats)) << r.out;
      EXPECT_EQ(stats.rfind("\tmin: ", 0), 0u) << stats;
      EXPECT_NE(stats.find("s max: "), std::string::npos) << stats;
      EXPECT_NE(stats.find("s std dev: "), std::string::npos) << stats;
      EXPECT_NE(stats.find("s window: "), std::string::npos) << stats;
    }
  }
  ASSERT_GE(rates.size(), 2u) << r.out;
  EXPECT_NEAR(rates.back(), 100.0, 10.0) << r.out;
}

TEST_F(CommandsTest, InfoCountsAndVerboseNamesTheNode) {
  const dds_entity_t talker = participant("/sensors/talker");
  const dds_entity_t wr =
      writer(talker, &tabv_msgs_Ping_desc, "/info_ping", "/sensors/talker", "ping", DDS_DURABILITY_TRANSIENT_LOCAL, 7);
  const dds_entity_t listener = participant("/listener");
  const dds_entity_t rd = reader(listener, &tabv_msgs_Ping_desc, "/info_ping", "/listener", "ping");

  const Result brief = run_until({"topic", "info", "/info_ping", "--wait", "1"}, [](const Result& x) {
    return x.out.find("Subscription count: 1") != std::string::npos;
  });
  EXPECT_EQ(brief.code, 0) << brief.err;
  EXPECT_EQ(brief.out, "Type: tabv::msgs::Ping\nPublisher count: 1\nSubscription count: 1\n");

  // The GIDs the tool must print are the endpoints' GUIDs.
  auto gid = [](dds_entity_t e) {
    dds_guid_t g;
    EXPECT_EQ(dds_get_guid(e, &g), DDS_RETCODE_OK);
    std::string s;
    char buf[4];
    for (int i = 0; i < 16; ++i) {
      std::snprintf(buf, sizeof buf, "%02x", g.v[i]);
      s += (i != 0 ? "." : "") + std::string(buf);
    }
    return s;
  };
  const Result r = run_until({"topic", "info", "/info_ping", "-v", "--wait", "1"},
                             [](const Result& x) { return x.out.find("Subscription count: 1") != std::string::npos; });
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "Type: tabv::msgs::Ping\n"
            "\n"
            "Publisher count: 1\n"
            "\n"
            "Node name: talker\n"
            "Node namespace: /sensors\n"
            "Topic type: tabv::msgs::Ping\n"
            "Endpoint type: PUBLISHER\n"
            "GID: " +
                gid(wr) +
                "\n"
                "QoS profile:\n"
                "  Reliability: RELIABLE\n"
                "  History (Depth): KEEP_LAST (7)\n"
                "  Durability: TRANSIENT_LOCAL\n"
                "  Lifespan: Infinite\n"
                "  Deadline: Infinite\n"
                "  Liveliness: AUTOMATIC\n"
                "  Liveliness lease duration: Infinite\n"
                "\n"
                "Subscription count: 1\n"
                "\n"
                "Node name: listener\n"
                "Node namespace: /\n"
                "Topic type: tabv::msgs::Ping\n"
                "Endpoint type: SUBSCRIPTION\n"
                "GID: " +
                gid(rd) +
                "\n"
                "QoS profile:\n"
                "  Reliability: BEST_EFFORT\n"
                "  History (Depth): KEEP_LAST (1)\n"
                "  Durability: VOLATILE\n"
                "  Lifespan: Infinite\n"
                "  Deadline: Infinite\n"
                "  Liveliness: AUTOMATIC\n"
                "  Liveliness lease duration: Infinite\n"
                "\n");
}

TEST_F(CommandsTest, NodeListShowsComponentsOnly) {
  participant("/talker");
  participant("/nav/planner");
  participant("/some_tool", tabv::dds::kUserDataTool);
  participant("/not_a_component", nullptr);

  // When all tests run in one process, the separate process of EchoFromAnotherProcess may still be
  // known: Cyclone forgets a remote participant that is gone at the latest when its lease expires.
  auto own = [](std::string out) {
    const std::string other = "/remote_talker\n";
    if (const auto pos = out.find(other); pos != std::string::npos) out.erase(pos, other.size());
    return out;
  };
  const std::string expected = "/nav/planner\n/talker\n";
  const Result r = run_until({"node", "list", "--wait", "1"}, [&](const Result& x) { return own(x.out) == expected; });
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(own(r.out), expected);
}

TEST_F(CommandsTest, UnknownTopicIsBadInputForEveryCommandThatReadsOne) {
  // One rule (tools/introspect/README.md): a topic without a publisher within --wait is bad input,
  // exit 2 with one line, for echo, hz, bw, delay and info alike.
  const std::string d = domain_arg();
  const Result echo = run({"topic", "echo", "/nope", "--domain", d, "--wait", "0.5"});
  EXPECT_EQ(echo.code, 2);
  EXPECT_EQ(echo.out, "");
  EXPECT_EQ(echo.err, "tabv topic echo: no publisher of '/nope' found on domain " + d + " within 0.5 s\n");
  for (const char* command : {"hz", "bw", "delay"}) {
    const Result r = run({"topic", command, "/nope", "--wait", "0.2"});
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_EQ(r.out, "") << command;
    EXPECT_EQ(r.err, std::string("tabv topic ") + command + ": no publisher of '/nope' found on domain " + d +
                         " within 0.2 s\n");
  }
  const Result info = run({"topic", "info", "/nope", "--wait", "0.2"});
  EXPECT_EQ(info.code, 2);
  EXPECT_EQ(info.err,
            "tabv topic info: no publisher or subscription of '/nope' found on domain " + d + " within 0.2 s\n");
}

TEST_F(CommandsTest, EchoTimeoutWithoutSamplesExitsOne) {
  // A publisher that never writes: found, but --once cannot be met within --timeout.
  const dds_entity_t pp = participant("/silent");
  writer(pp, &tabv_msgs_Ping_desc, "/silent_ping", "/silent", "ping");
  const Result r = run({"topic", "echo", "/silent_ping", "--once", "--wait", "5", "--timeout", "0.3"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "tabv topic echo: received 0 of 1 sample(s) on '/silent_ping' within 0.3 s\n");
}

TEST_F(CommandsTest, UsageErrorsExitTwo) {
  EXPECT_EQ(run({"topic", "echo"}).code, 2);                         // TOPIC missing
  EXPECT_EQ(run({"topic"}).code, 2);                                 // no subcommand
  EXPECT_EQ(run({"topic", "list", "--domain", "999"}).code, 2);      // out of range
  EXPECT_EQ(run({"topic", "list", "--bogus"}).code, 2);              // unknown option
  EXPECT_EQ(run({"topic", "hz", "/x", "--window", "0"}).code, 2);    // not positive
  EXPECT_EQ(run({"topic", "echo", "/x", "--count", "-1"}).code, 2);  // not positive
  EXPECT_EQ(run({"node"}).code, 2);

  setenv("TABV_DOMAIN_ID", "oops", 1);
  const Result env = run({"node", "list", "--wait", "0"});
  setenv("TABV_DOMAIN_ID", domain_arg().c_str(), 1);
  EXPECT_EQ(env.code, 2);
  EXPECT_EQ(env.err, "tabv node list: TABV_DOMAIN_ID: domain id 'oops' is not an integer\n");
}

TEST_F(CommandsTest, HelpExitsZero) {
  for (const std::vector<std::string>& cmd : std::vector<std::vector<std::string>>{{"topic", "list"},
                                                                                   {"topic", "echo"},
                                                                                   {"topic", "hz"},
                                                                                   {"topic", "info"},
                                                                                   {"topic", "bw"},
                                                                                   {"topic", "delay"},
                                                                                   {"topic", "pub"},
                                                                                   {"topic", "type"},
                                                                                   {"topic", "find"},
                                                                                   {"node", "list"},
                                                                                   {"node", "info"},
                                                                                   {"param", "list"},
                                                                                   {"param", "get"},
                                                                                   {"interface", "show"}}) {
    std::vector<std::string> args = cmd;
    args.push_back("--help");
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << cmd[0] << " " << cmd[1];
    EXPECT_NE(r.out.find("--domain"), std::string::npos) << r.out;
  }
}

// ---- echo --field / --csv -----------------------------------------------------------------------

TEST_F(CommandsTest, EchoFieldAndCsvShowWhatWasPublished) {
  const dds_entity_t pp = participant("/talker");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/echo_field", "/talker", "ping");
  PingSample ping;  // the reference: its values, as PingSample sets them
  publish_periodically(wr, &ping.msg, std::chrono::milliseconds(10));
  auto echo = [](std::vector<std::string> extra) {
    std::vector<std::string> args{"topic", "echo", "/echo_field", "--once", "--wait", "5", "--timeout", "5"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  struct Case {
    std::vector<std::string> args;
    std::string out;
  };
  for (const Case& c : std::vector<Case>{
           {{"--field", "position"}, "x: 1.5\ny: -2.0\nz: 0.25\n---\n"},
           {{"--field", "position.y"}, "-2.0\n---\n"},
           {{"--field", "samples[2]"}, "2.5\n---\n"},
           {{"--field", "samples"}, "[0.5, 1.0, 2.5]\n---\n"},
           {{"--field", "header.frame_id"}, "'world'\n---\n"},
           {{"--field", "seq"}, "42\n---\n"},
           {{"--csv"}, "1234567890123,world,42,1.5,-2.0,0.25,0.5,1.0,2.5,hello\n"},
           {{"--csv", "--field", "position"}, "1.5,-2.0,0.25\n"},
           {{"--csv", "--field", "samples[1]"}, "1.0\n"},
       }) {
    const Result r = echo(c.args);
    EXPECT_EQ(r.code, 0) << c.args.back() << ": " << r.err;
    EXPECT_EQ(r.out, c.out) << c.args.back();
    EXPECT_EQ(r.err, "") << c.args.back();
  }
  // An index beyond this sample's sequence: nothing printed for it, and said once.
  const Result beyond = echo({"--field", "samples[3]"});
  EXPECT_EQ(beyond.code, 0) << beyond.err;
  EXPECT_EQ(beyond.out, "");
  EXPECT_NE(beyond.err.find("a sample has no value at 'samples[3]'"), std::string::npos) << beyond.err;
}

TEST_F(CommandsTest, EchoFieldOfAnotherShapeIsBadInput) {
  const dds_entity_t pp = participant("/talker");
  writer(pp, &tabv_msgs_Ping_desc, "/echo_bad_field", "/talker", "ping");
  struct Case {
    std::string field;
    std::string err;
  };
  for (const Case& c : std::vector<Case>{
           {"positon",
            "field 'positon': 'positon' is no member of tabv::msgs::Ping (members: header, seq, position, samples, "
            "text)"},
           {"position.w", "field 'position.w': 'w' is no member of 'position' (members: x, y, z)"},
           {"seq[0]", "field 'seq[0]': 'seq' is no sequence or array"},
           {"seq.x", "field 'seq.x': 'seq' has no members"},
           {"samples[x]", "field 'samples[x]': '[x]' is not an index"},
       }) {
    const Result r = run({"topic", "echo", "/echo_bad_field", "--field", c.field, "--wait", "5", "--timeout", "1"});
    EXPECT_EQ(r.code, 2) << c.field << ": " << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "tabv topic echo: " + c.err + " (topic '/echo_bad_field')\n");
  }
}

// ---- losses ---------------------------------------------------------------------------------------

TEST_F(CommandsTest, EchoOfAFastTopicLosesNothing) {
  // 5000 samples/s for 3 s from another process, reliable with a writer history of 10 (the
  // issue's case: a reader history of 10 lost samples silently). Seq counts up: the reference.
  Child publisher({TABV_INTROSPECT_TEST_PUBLISHER, "/fast", "5000", "3", "count"});
  ASSERT_TRUE(publisher.started());
  const Result r = run({"topic", "echo", "/fast", "--csv", "--field", "seq", "--wait", "6", "--timeout", "4"});
  publisher.stop();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::vector<std::string> seqs = lines_of(r.out);
  ASSERT_GE(seqs.size(), 2000u) << r.out.substr(0, 200);
  const long first = std::stol(seqs.front());
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    ASSERT_EQ(std::stol(seqs[i]), first + static_cast<long>(i)) << "sample " << i << ": a gap";
  }
}

TEST_F(CommandsTest, EchoHzBwAndDelayReportLostSamplesAndExitOne) {
  // A best-effort burst against a reader that may queue 1 sample: it rejects most of them, and
  // best-effort samples are not resent. Lost samples are status 1 for all four (bad input is 2).
  Child publisher({TABV_INTROSPECT_TEST_PUBLISHER, "/burst", "100000", "16", "best_effort"});
  ASSERT_TRUE(publisher.started());
  const Result echo =
      run({"topic", "echo", "/burst", "--field", "seq", "--max-queued", "1", "--wait", "6", "--timeout", "2"});
  EXPECT_EQ(echo.code, 1) << echo.err;
  EXPECT_NE(echo.err.find("tabv topic echo: '/burst': "), std::string::npos) << echo.err;
  EXPECT_NE(echo.err.find(" sample(s) lost ("), std::string::npos) << echo.err;
  EXPECT_NE(echo.err.find("sample(s) of '/burst' lost: the output is incomplete\n"), std::string::npos) << echo.err;

  const Result hz = run({"topic", "hz", "/burst", "--max-queued", "1", "--wait", "6", "--duration", "2"});
  EXPECT_EQ(hz.code, 1) << hz.err;
  EXPECT_NE(hz.err.find("tabv topic hz: '/burst': "), std::string::npos) << hz.err;
  EXPECT_NE(hz.err.find("sample(s) of '/burst' lost: the figures count only those received\n"), std::string::npos)
      << hz.err;

  for (const char* command : {"bw", "delay"}) {
    const Result r = run({"topic", command, "/burst", "--max-queued", "1", "--wait", "6", "--duration", "2"});
    EXPECT_EQ(r.code, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("tabv topic ") + command + ": '/burst': "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("sample(s) of '/burst' lost: the figures count only those received\n"), std::string::npos)
        << r.err;
  }
}

// ---- bw, delay -------------------------------------------------------------------------------------

TEST_F(CommandsTest, BwReportsTheSerializedSizeAndRate) {
  // The reference, by hand: PingSample in XCDR1 (8-byte values aligned to 8 from the payload's
  // start): header.stamp_ns 0-8, frame_id "world" 8-18 (4 + 6), seq 24-32, position 32-56,
  // samples: length 56-60, 3 doubles 64-88, text 88-(92 + length + 1). The payload is padded to a
  // multiple of 4 (RTPS), after the 4-byte encapsulation header.
  struct Case {
    const char* text;
    int size;
  };
  int topic_number = 0;
  for (const Case& c : {Case{"hello", 4 + 100}, Case{"hello, world", 4 + 108}}) {  // payloads 98, 105
    const std::string topic = "/bw_ping" + std::to_string(topic_number++);
    const dds_entity_t pp = participant("/talker");
    const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, topic, "/talker", "ping");
    PingSample ping;
    ping.msg.text = const_cast<char*>(c.text);
    publish_periodically(wr, &ping.msg, std::chrono::milliseconds(10));  // 100 Hz
    const Result r = run({"topic", "bw", topic, "--wait", "5", "--duration", "2.2"});
    stop_publishing();
    EXPECT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> lines = lines_of(r.out);
    ASSERT_GE(lines.size(), 2u) << r.out;
    const std::string size = std::to_string(c.size) + " B";
    EXPECT_EQ(lines.back(), "\tMessage size mean: " + size + " min: " + size + " max: " + size) << r.out;
    // E.g. "10.40 KB/s from 100 messages": 100 Hz x 104 B.
    const std::string& rate_line = lines[lines.size() - 2];
    ASSERT_NE(rate_line.find(" KB/s from "), std::string::npos) << rate_line;
    EXPECT_NEAR(std::atof(rate_line.c_str()), 100.0 * c.size / 1000.0, 1.5) << rate_line;
    EXPECT_NE(rate_line.find(" from 100 messages"), std::string::npos) << rate_line;
  }
}

TEST_F(CommandsTest, DelayOnTheWallClockFromHeaderStamps) {
  // Each sample stamped 0.5 s before it is written (system time, as the runtime's WallClock).
  const dds_entity_t pp = participant("/talker");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/delay_ping", "/talker", "ping");
  PingSample ping;
  std::atomic<bool> stop{false};
  std::thread pub([&] {
    while (!stop) {
      ping.msg.header.stamp_ns = dds_time() - DDS_MSECS(500);
      dds_write(wr, &ping.msg);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const Result r = run({"topic", "delay", "/delay_ping", "--wait", "5", "--duration", "2.2"});
  stop = true;
  pub.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("delay of '/delay_ping' from header.stamp_ns to the wall clock\n", 0), 0u) << r.out;
  const std::vector<double> delays = values_after(r.out, "average delay: ");
  ASSERT_GE(delays.size(), 1u) << r.out;
  EXPECT_NEAR(delays.back(), 0.5, 0.05) << r.out;
}

TEST_F(CommandsTest, DelayOnTheSimClock) {
  // A /clock at 1 ms steps and samples stamped 250 ms of sim time before the clock (the wall
  // clock is far away from these stamps: only the sim clock gives 0.25).
  const dds_entity_t pp = participant("/sim");
  const dds_entity_t clock = writer(pp, &tabv_msgs_Clock_desc, "/clock", "/sim", "clock");
  const dds_entity_t wr = writer(pp, &tabv_msgs_Ping_desc, "/delay_sim", "/sim", "ping");
  PingSample ping;
  std::atomic<bool> stop{false};
  std::thread pub([&] {
    tabv_msgs_Clock c{};
    for (int64_t k = 1000; !stop; ++k) {
      c.now_ns = k * 1000000;
      dds_write(clock, &c);
      ping.msg.header.stamp_ns = c.now_ns - 250000000;
      dds_write(wr, &ping.msg);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const Result r = run({"topic", "delay", "/delay_sim", "--wait", "5", "--duration", "2.2"});
  stop = true;
  pub.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("delay of '/delay_sim' from header.stamp_ns to the sim time of /clock\n", 0), 0u) << r.out;
  const std::vector<double> delays = values_after(r.out, "average delay: ");
  ASSERT_GE(delays.size(), 1u) << r.out;
  EXPECT_NEAR(delays.back(), 0.25, 0.002) << r.out;
}

// ---- type, find, node info ------------------------------------------------------------------------

TEST_F(CommandsTest, TypeAndFind) {
  const dds_entity_t talker = participant("/talker");
  writer(talker, &tabv_msgs_Ping_desc, "/tf_ping", "/talker", "ping");
  const dds_entity_t listener = participant("/listener");
  reader(listener, &tabv_msgs_Odometry_desc, "/tf_odom", "/listener", "odom");

  const Result type = run({"topic", "type", "/tf_ping", "--wait", "5"});
  EXPECT_EQ(type.code, 0) << type.err;
  EXPECT_EQ(type.out, "tabv::msgs::Ping\n");
  const Result sub_type = run({"topic", "type", "tf_odom", "--wait", "5"});
  EXPECT_EQ(sub_type.out, "tabv::msgs::Odometry\n");

  const Result find = run_until({"topic", "find", "tabv::msgs::Odometry", "--wait", "1"},
                                [](const Result& x) { return x.out == "/tf_odom\n"; });
  EXPECT_EQ(find.code, 0) << find.err;
  EXPECT_EQ(find.out, "/tf_odom\n");
}

TEST_F(CommandsTest, NodeInfoListsItsEndpoints) {
  const dds_entity_t pp = participant("/ns/planner");
  writer(pp, &tabv_msgs_Trajectory_desc, "/ni_trajectory", "/ns/planner", "trajectory");
  writer(pp, &tabv_msgs_Status_desc, "/ns/planner/status", "/ns/planner", "~/status");
  reader(pp, &tabv_msgs_Odometry_desc, "/ni_odom", "/ns/planner", "odom");
  const dds_entity_t other = participant("/other");
  writer(other, &tabv_msgs_Ping_desc, "/ni_other", "/other", "ping");

  const std::string expected =
      "/ns/planner\n"
      "  Subscribers:\n"
      "    /ni_odom: tabv::msgs::Odometry\n"
      "  Publishers:\n"
      "    /ni_trajectory: tabv::msgs::Trajectory\n"
      "    /ns/planner/status: tabv::msgs::Status\n";
  const Result r =
      run_until({"node", "info", "/ns/planner", "--wait", "1"}, [&](const Result& x) { return x.out == expected; });
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, expected);
}

// ---- pub ---------------------------------------------------------------------------------------------

/// A reader of Ping on `topic` as a component's subscription (what gives `topic pub` the type).
dds_entity_t ping_subscription(dds_entity_t pp, const std::string& topic) {
  const dds_entity_t tp =
      dds_create_topic(pp, &tabv_msgs_Ping_desc, tabv::dds::to_dds_topic_name(topic).c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_entity_name(qos, "/listener/ping");
  const dds_entity_t rd = dds_create_reader(pp, tp, qos, nullptr);
  dds_delete_qos(qos);
  EXPECT_GT(rd, 0) << dds_strretcode(rd);
  return rd;
}

/// Calls `each` with every Ping `rd` takes, waiting up to 2 s until `n` came; returns how many.
std::size_t take_pings(dds_entity_t rd, std::size_t n, const std::function<void(const tabv_msgs_Ping&)>& each) {
  std::size_t got = 0;
  for (int i = 0; i < 200 && got < n; ++i) {
    void* samples[4] = {};
    dds_sample_info_t infos[4];
    const dds_return_t k = dds_take(rd, samples, infos, 4, 4);
    for (dds_return_t j = 0; j < k; ++j) {
      if (!infos[j].valid_data) continue;
      each(*static_cast<const tabv_msgs_Ping*>(samples[j]));
      ++got;
    }
    if (k > 0) dds_return_loan(rd, samples, k);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return got;
}

/// The (stamp, text) of the Pings `rd` takes, waiting up to 2 s for `n`.
std::vector<std::pair<int64_t, std::string>> take_stamps(dds_entity_t rd, std::size_t n) {
  std::vector<std::pair<int64_t, std::string>> got;
  take_pings(rd, n, [&](const tabv_msgs_Ping& m) { got.emplace_back(m.header.stamp_ns, m.text); });
  return got;
}

TEST_F(CommandsTest, PubWritesTheGivenFieldsWithTheDiscoveredType) {
  // A subscription alone gives the type; its reader gets exactly what the YAML says.
  const dds_entity_t pp = participant("/listener");
  const dds_entity_t tp =
      dds_create_topic(pp, &tabv_msgs_Ping_desc, tabv::dds::to_dds_topic_name("/pub_ping").c_str(), nullptr, nullptr);
  dds_qos_t* qos = endpoint_qos("/listener", "ping", DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 10);
  const dds_entity_t rd = dds_create_reader(pp, tp, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(rd, 0);
  const Result r = run({"topic", "pub", "/pub_ping",
                        "{header: {stamp_ns: -5, frame_id: odom}, seq: 7, position: {x: 1.5, z: -2}, "
                        "samples: [0.25, 3], text: 'it''s 7'}",
                        "--times", "3", "--rate", "20", "--wait", "5"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("publishing #3\n"), std::string::npos) << r.out;
  const std::size_t got = take_pings(rd, 3, [](const tabv_msgs_Ping& m) {
    EXPECT_EQ(m.header.stamp_ns, -5);
    EXPECT_STREQ(m.header.frame_id, "odom");
    EXPECT_EQ(m.seq, 7u);
    EXPECT_EQ(m.position.x, 1.5);
    EXPECT_EQ(m.position.y, 0.0);  // not given: zero
    EXPECT_EQ(m.position.z, -2.0);
    ASSERT_EQ(m.samples._length, 2u);
    EXPECT_EQ(m.samples._buffer[0], 0.25);
    EXPECT_EQ(m.samples._buffer[1], 3.0);
    EXPECT_STREQ(m.text, "it's 7");
  });
  EXPECT_EQ(got, 3u);
}

TEST_F(CommandsTest, PubStampsNowOnTheWallClockAtEachPublish) {
  // The reference: this process's system time before and after (the runtime's WallClock reads it
  // too). A string field keeps the word.
  const dds_entity_t rd = ping_subscription(participant("/listener"), "/pub_now");
  const int64_t before = dds_time();
  const Result r = run({"topic", "pub", "/pub_now", "{header: {stamp_ns: now}, text: now}", "--times", "3", "--rate",
                        "10", "--clock", "wall", "--wait", "5"});
  const int64_t after = dds_time();
  ASSERT_EQ(r.code, 0) << r.err;
  const auto got = take_stamps(rd, 3);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_GE(got[i].first, before) << i;
    EXPECT_LE(got[i].first, after) << i;
    EXPECT_EQ(got[i].second, "now");
    // Stamped at each publish, 0.1 s apart (--rate 10), not once.
    if (i > 0) {
      EXPECT_GE(got[i].first - got[i - 1].first, 80000000) << i;
    }
  }
  // What pub prints is the first write's stamp.
  const std::string shown = "{\"header\":{\"stamp_ns\":" + std::to_string(got[0].first) + "}";
  EXPECT_NE(r.out.find(shown), std::string::npos) << r.out;
}

TEST_F(CommandsTest, PubStampsNowWithTheSimTimeOfClock) {
  // A /clock standing at 4242.000000123 s of sim time: `now` is that, not the wall clock; also with
  // --clock auto (the default), as /clock has a publisher.
  const dds_entity_t sim = participant("/sim");
  const dds_entity_t clock = writer(sim, &tabv_msgs_Clock_desc, "/clock", "/sim", "clock");
  tabv_msgs_Clock c{};
  c.now_ns = 4242000000123;
  publish_periodically(clock, &c, std::chrono::milliseconds(5));
  const dds_entity_t rd = ping_subscription(participant("/listener"), "/pub_sim_now");
  for (const char* mode : {"sim", "auto"}) {
    const Result r = run({"topic", "pub", "/pub_sim_now", "{header: {stamp_ns: now}, seq: 2}", "--once", "--clock",
                          mode, "--wait", "5"});
    ASSERT_EQ(r.code, 0) << mode << ": " << r.err;
    const auto got = take_stamps(rd, 1);
    ASSERT_EQ(got.size(), 1u) << mode;
    EXPECT_EQ(got[0].first, 4242000000123) << mode;
  }
}

TEST_F(CommandsTest, PubBadInputExitsTwoWithOneLine) {
  const dds_entity_t pp = participant("/talker");
  writer(pp, &tabv_msgs_Ping_desc, "/pub_bad", "/talker", "ping");
  struct Case {
    std::vector<std::string> args;
    std::string err_start;
  };
  for (const Case& c : std::vector<Case>{
           {{"/pub_bad", "{seqq: 1}"},
            "tabv topic pub: field 'seqq': no such member (members: header, seq, position, samples, text) (type "
            "tabv::msgs::Ping)"},
           {{"/pub_bad", "{position: {x: 1, w: 2}}"},
            "tabv topic pub: field 'position.w': no such member (members of 'position': x, y, z)"},
           {{"/pub_bad", "{seq: abc}"},
            "tabv topic pub: field 'seq': expected an integer in [0, 18446744073709551615]"},
           {{"/pub_bad", "{seq: -1}"}, "tabv topic pub: field 'seq': expected an integer in [0, "},
           {{"/pub_bad", "{position: {x: fast}}"}, "tabv topic pub: field 'position.x': expected a number"},
           {{"/pub_bad", "{text: [1]}"}, "tabv topic pub: field 'text': expected a string"},
           {{"/pub_bad", "{samples: 3}"}, "tabv topic pub: field 'samples': expected an array"},
           {{"/pub_bad", "{seq: [1}"}, "tabv topic pub: cannot parse the values as YAML: "},
           {{"/pub_bad", "[1, 2]"}, "tabv topic pub: the values must be a YAML map of field: value"},
           {{"/pub_bad", "{}", "--qos", "fast"}, "tabv topic pub: --qos: "},
           {{"/pub_bad", "{}", "--rate", "0"}, "tabv topic pub: --rate must be positive"},
           {{"/pub_bad", "{seq: now}"},
            "tabv topic pub: field 'seq': now stamps int64 fields (nanoseconds), not uint64"},
           {{"/pub_bad", "{position: {x: now}}"},
            "tabv topic pub: field 'position.x': now stamps int64 fields (nanoseconds), not double"},
           {{"/pub_bad", "{header: {stamp_ns: now}}", "--clock", "moon"},
            "tabv topic pub: --clock must be auto, wall or sim, not 'moon'"},
           {{"/pub_bad", "{header: {stamp_ns: now}}", "--clock", "sim"},
            "tabv topic pub: --clock sim: no publisher of '/clock' found on domain "},
           {{"/pub_nope", "{}"}, "tabv topic pub: no publisher or subscription of '/pub_nope' found on domain "},
       }) {
    std::vector<std::string> args{"topic", "pub"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--wait", c.args[0] == "/pub_nope" ? "0.3" : "5", "--once"});
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << c.args[1] << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.args[1];
    EXPECT_EQ(r.err.rfind(c.err_start, 0), 0u) << c.args[1] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// ---- interface show ----------------------------------------------------------------------------------

TEST_F(CommandsTest, InterfaceShowPrintsTheIdl) {
  // A tabv message needs no domain: the reference is idl/tabv/msgs/System.idl and Common.idl.
  const Result ping = run({"interface", "show", "tabv::msgs::Ping", "--wait", "0"});
  EXPECT_EQ(ping.code, 0) << ping.err;
  EXPECT_EQ(ping.out,
            "@final\nstruct tabv::msgs::Header {\n  int64 stamp_ns;\n  string frame_id;\n};\n\n"
            "@final\nstruct tabv::msgs::Vector3 {\n  double x;\n  double y;\n  double z;\n};\n\n"
            "@final\nstruct tabv::msgs::Ping {\n  tabv::msgs::Header header;\n  uint64 seq;\n"
            "  tabv::msgs::Vector3 position;\n  sequence<double> samples;\n  string text;\n};\n");
  // Another type: from an endpoint of the domain (printer_types.idl).
  const dds_entity_t pp = participant("/everything");
  writer(pp, &printer_test_Everything_desc, "/iface_everything", "/everything", "out");
  const Result e = run({"interface", "show", "printer_test::Everything", "--wait", "5"});
  EXPECT_EQ(e.code, 0) << e.err;
  for (const char* part :
       {"@mutable\nstruct printer_test::Loose {\n", "  @optional double y;\n", "  double grid[2][3];\n",
        "  sequence<sequence<int32>> nested;\n", "  string<5> bs;\n", "enum printer_test::Colour {\n",
        "  @optional printer_test::Inner maybe_inner;\n", "struct printer_test::Everything {\n"}) {
    EXPECT_NE(e.out.find(part), std::string::npos) << part << "\n" << e.out;
  }
  const Result unknown = run({"interface", "show", "tabv::msgs::Nope", "--wait", "0.3"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.err.rfind("tabv interface show: unknown type 'tabv::msgs::Nope': no tabv message, and no "
                              "publisher or subscription of it on domain ",
                              0),
            0u)
      << unknown.err;
}

// ---- bad input of the new commands -----------------------------------------------------------------

TEST_F(CommandsTest, NewCommandsBadInputExitsTwoWithOneLine) {
  const dds_entity_t pp = participant("/clocked");
  writer(pp, &tabv_msgs_Clock_desc, "/bi_clock", "/clocked", "clock");
  const std::string d = domain_arg();
  struct Case {
    std::vector<std::string> args;
    std::string err;  // the whole line, or its start when it ends in "..."
  };
  for (const Case& c : std::vector<Case>{
           {{"topic", "type", "/nope", "--wait", "0.2"},
            "tabv topic type: no publisher or subscription of '/nope' found on domain " + d + " within 0.2 s"},
           {{"topic", "find", "tabv::msgs::Nope", "--wait", "0.2"},
            "tabv topic find: no topic of type 'tabv::msgs::Nope' found on domain " + d + " within 0.2 s"},
           {{"topic", "delay", "/bi_clock", "--wait", "5"},
            "tabv topic delay: type tabv::msgs::Clock of '/bi_clock' has no header.stamp_ns: topic delay needs "
            "messages with a header"},
           {{"topic", "delay", "/bi_clock", "--clock", "moon", "--wait", "0.2"},
            "tabv topic delay: --clock must be auto, wall or sim, not 'moon'"},
           {{"topic", "bw", "/bi_clock", "--max-queued", "0", "--wait", "0.2"},
            "tabv topic bw: --max-queued must be at least 1"},
           {{"node", "info", "/nope", "--wait", "0.2"},
            "tabv node info: no node '/nope' found on domain " + d + " within 0.2 s (nodes: ..."},
           {{"param", "list", "/nope", "--wait", "0.2"},
            "tabv param list: no node '/nope' found on domain " + d + " within 0.2 s"},
           {{"param", "get", "/nope", "rate_hz", "--wait", "0.2"},
            "tabv param get: no node '/nope' found on domain " + d + " within 0.2 s"},
           {{"param", "list", "/clocked", "--wait", "1"},
            "tabv param list: node '/clocked' publishes no params on '/clocked/params'"},
       }) {
    const Result r = run(c.args);
    const std::string what = c.args[0] + " " + c.args[1] + " " + c.args[2];
    EXPECT_EQ(r.code, 2) << what << ": " << r.err;
    EXPECT_EQ(r.out, "") << what;
    if (c.err.size() > 3 && c.err.compare(c.err.size() - 3, 3, "...") == 0) {
      EXPECT_EQ(r.err.rfind(c.err.substr(0, c.err.size() - 3), 0), 0u) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    } else {
      EXPECT_EQ(r.err, c.err + "\n") << what;
    }
  }
}

}  // namespace
}  // namespace tabv::introspect
