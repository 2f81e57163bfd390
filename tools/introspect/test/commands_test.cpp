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
#include "tabv/msgs.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"

extern char** environ;

namespace tabv::introspect {
namespace {

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs `tabv <args...>` in-process.
Result run(const std::vector<std::string>& args) {
  CLI::App app("tabv");
  Result r;
  int exit_code = -1;
  std::ostringstream out;
  std::ostringstream err;
  register_commands(app, &exit_code, out, err);
  r.code = parse_and_run(app, args, &exit_code, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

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

dds_domainid_t g_domain = 0;
dds_entity_t g_observer = 0;

class CommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_domain = static_cast<dds_domainid_t>(tabv::testing::isolate_dds());
    tabv::dds::ensure_domain(g_domain);
    // Keep one participant for the whole process: Cyclone 0.10 drops the disposal of a remote
    // participant that arrives while the process has no participant at all (between two tool
    // runs), so a stopped remote publisher would linger until its lease (10 s) expires.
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
  std::vector<std::string> args = {TABV_INTROSPECT_TEST_PUBLISHER, topic, "50", "20"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);

  const Result r = run({"topic", "echo", topic, "--once", "--wait", "6", "--timeout", "3"});
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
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

TEST_F(CommandsTest, UnknownTopicExitsOneWithAClearMessage) {
  const std::string d = domain_arg();
  const Result echo = run({"topic", "echo", "/nope", "--domain", d, "--wait", "0.5"});
  EXPECT_EQ(echo.code, 1);
  EXPECT_EQ(echo.out, "");
  EXPECT_EQ(echo.err, "tabv topic echo: no publisher of '/nope' found on domain " + d + " within 0.5 s\n");

  const Result hz = run({"topic", "hz", "/nope", "--wait", "0.2"});
  EXPECT_EQ(hz.code, 1);
  EXPECT_EQ(hz.err, "tabv topic hz: no publisher of '/nope' found on domain " + d + " within 0.2 s\n");

  const Result info = run({"topic", "info", "/nope", "--wait", "0.2"});
  EXPECT_EQ(info.code, 1);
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
  for (const char* sub : {"list", "echo", "hz", "info"}) {
    const Result r = run({"topic", sub, "--help"});
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--domain"), std::string::npos) << r.out;
  }
  const Result node = run({"node", "list", "--help"});
  EXPECT_EQ(node.code, 0);
  EXPECT_NE(node.out.find("--domain"), std::string::npos) << node.out;
}

}  // namespace
}  // namespace tabv::introspect
