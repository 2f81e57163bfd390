// `tabv bag record | info | play` against a graph running in another process (`tabv run`), as a
// user would use them. The recordings are read back with an independent MCAP reader, the
// @mcap/core npm package (tests/bag/read_mcap.js; tools/setup.sh installs it into build/npm): its
// magic, index, schemas, channels, message counts, and every decoded message against the content
// rule of the example talker that published it.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "bag/mcap_core.hpp"
#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

ProcessResult tabv(const std::vector<std::string>& args, std::chrono::milliseconds timeout = 30s) {
  std::vector<std::string> all{TABV_EXE};
  all.insert(all.end(), args.begin(), args.end());
  ProcessResult r = run_process(all, timeout);
  EXPECT_FALSE(r.hung) << "tabv hung";
  return r;
}

int line_count(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

/// The example talker's content rule for message n (components/examples/talker/component.cpp).
void expect_talker_message(const json& m, const std::string& text, int samples) {
  const double n = m.at("seq").get<double>();
  EXPECT_EQ(m.at("header").at("frame_id"), "world") << m;
  EXPECT_TRUE(m.at("header").at("stamp_ns").is_number_integer()) << m;
  EXPECT_EQ(m.at("position").at("x").get<double>(), n) << m;
  EXPECT_EQ(m.at("position").at("y").get<double>(), 2 * n) << m;
  EXPECT_EQ(m.at("position").at("z").get<double>(), 3 * n) << m;
  ASSERT_EQ(m.at("samples").size(), static_cast<std::size_t>(samples)) << m;
  for (int k = 0; k < samples; ++k) EXPECT_EQ(m.at("samples")[k].get<double>(), n + 0.5 * k) << m;
  EXPECT_EQ(m.at("text"), text + " " + std::to_string(m.at("seq").get<long>())) << m;
}

/// The seq values are consecutive: no sample between the first and the last was lost.
void expect_consecutive(const std::vector<json>& messages) {
  ASSERT_FALSE(messages.empty());
  const long first = messages.front().at("seq").get<long>();
  for (std::size_t i = 0; i < messages.size(); ++i) {
    ASSERT_EQ(messages[i].at("seq").get<long>(), first + static_cast<long>(i)) << "message " << i;
  }
}

// A talker at 100 Hz on /ping (reliable, volatile) and one at 2 Hz on /latched (transient local),
// running for the whole test suite of this process.
class Bag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    isolate_dds();
    dir_ = "/tmp/tabv_test_bag_" + std::to_string(getpid());
    std::filesystem::create_directories(dir_);
    graph_path_ = dir_ + "/graph.yaml";
    std::ofstream(graph_path_) << "components:\n"
                                  "  - {name: talker, library: tabv_example_talker, params: {rate_hz: 100, text: hi, "
                                  "samples: 20}}\n"
                                  "  - {name: slow, library: tabv_example_talker, params: {rate_hz: 2, text: slow, "
                                  "samples: 3}, remap: {ping: /latched}, qos: {ping: latched}}\n"
                                  "  - {name: listener, library: tabv_example_listener, params: {log_each: false}}\n";
    run_ = new Process({TABV_EXE, "run", graph_path_, "--duration", "120"});
  }
  static void TearDownTestSuite() {
    run_->signal(SIGINT);
    run_->wait(5s);
    delete run_;
    std::filesystem::remove_all(dir_);
  }
  static Process* run_;
  static std::string dir_;
  static std::string graph_path_;
};
Process* Bag::run_ = nullptr;
std::string Bag::dir_;
std::string Bag::graph_path_;

TEST_F(Bag, RecordForADurationThenTheIndependentReaderAndInfoAgree) {
  const std::string file = dir_ + "/duration.mcap";
  ProcessResult r = tabv({"bag", "record", "/ping", "/latched", "-o", file, "--duration", "3", "--wait", "10"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("recording '/ping' (tabv::msgs::Ping, reliable, volatile)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("recording '/latched' (tabv::msgs::Ping, reliable, transient_local)"), std::string::npos)
      << r.out;

  std::string why;
  if (!mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = read_with_mcap_core(file);
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(f.at("schemas").size(), 1u) << "one schema per type";
  EXPECT_EQ(f.at("schemas")[0].at("name"), "tabv::msgs::Ping");
  const json& props = f.at("schemas")[0].at("data").at("properties");
  EXPECT_EQ(props.at("position").at("properties").at("x").at("type"), "number");
  EXPECT_EQ(props.at("seq").at("type"), "integer");
  EXPECT_EQ(props.at("samples").at("type"), "array");
  EXPECT_EQ(props.at("text").at("type"), "string");
  ASSERT_EQ(f.at("channels").size(), 2u);
  for (const json& c : f.at("channels")) {
    const json& md = c.at("metadata");
    EXPECT_EQ(md.at("dds_type"), "tabv::msgs::Ping");
    EXPECT_EQ(md.at("dds_topic"), "rt" + c.at("topic").get<std::string>());
    EXPECT_EQ(md.at("reliability"), "reliable");
    EXPECT_EQ(md.at("durability"), c.at("topic") == "/latched" ? "transient_local" : "volatile");
    EXPECT_FALSE(md.at("dds_type_information").get<std::string>().empty());
    EXPECT_FALSE(md.at("dds_ops").get<std::string>().empty());
  }
  const std::vector<json> ping = check_file(f, "/ping");
  EXPECT_GE(ping.size(), 150u) << "3 s at 100 Hz";
  expect_consecutive(ping);
  for (const json& m : ping) expect_talker_message(m, "hi", 20);
  const std::vector<json> latched = check_file(f, "/latched");
  ASSERT_GE(latched.size(), 1u);
  expect_consecutive(latched);
  for (const json& m : latched) expect_talker_message(m, "slow", 3);

  ProcessResult info = tabv({"bag", "info", file});
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("Messages:  " + std::to_string(f.at("messages").size()) + "\n"), std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("Channels:  2\n"), std::string::npos) << info.out;
  const std::regex ping_row(R"(/ping +tabv::msgs::Ping +(\d+)  json +reliable, volatile)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info.out, m, ping_row)) << info.out;
  EXPECT_EQ(std::stoul(m[1]), ping.size()) << info.out;
  EXPECT_NE(info.out.find("reliable, transient_local"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("Duration:  "), std::string::npos) << info.out;
}

TEST_F(Bag, RecordAllEndedByCtrlCIsAValidFile) {
  const std::string file = dir_ + "/sigint.mcap";
  Process rec({TABV_EXE, "bag", "record", "-a", "-o", file, "--wait", "2"});
  ASSERT_TRUE(rec.wait_for_output("recording '/ping'", 30s)) << rec.output();
  // A topic that appears after the recording started is recorded too.
  Process late({TABV_TEST_PUBLISHER, "/late", "50", "20"});
  ASSERT_TRUE(rec.wait_for_output("recording '/late' (tabv::msgs::Ping, reliable, volatile)", 30s)) << rec.output();
  std::this_thread::sleep_for(1500ms);
  rec.signal(SIGINT);
  ASSERT_TRUE(rec.wait(20s)) << rec.output();
  ASSERT_EQ(rec.exit_code(), 0) << rec.output();
  EXPECT_NE(rec.output().find("messages on "), std::string::npos) << rec.output();

  ProcessResult info = tabv({"bag", "info", file});
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("/ping"), std::string::npos) << info.out;

  std::string why;
  if (!mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = read_with_mcap_core(file);
  ASSERT_FALSE(f.is_null());
  std::set<std::string> topics;
  for (const json& c : f.at("channels")) topics.insert(c.at("topic").get<std::string>());
  EXPECT_EQ(topics.count("/ping"), 1u) << f.at("channels");
  EXPECT_EQ(topics.count("/latched"), 1u) << f.at("channels");
  const std::vector<json> ping = check_file(f, "/ping");
  EXPECT_GE(ping.size(), 50u);
  expect_consecutive(ping);
  for (const json& m : ping) expect_talker_message(m, "hi", 20);
  // tools/introspect/test/test_publisher.cpp writes one fixed sample.
  const std::vector<json> from_late = check_file(f, "/late");
  EXPECT_GE(from_late.size(), 20u) << "1.5 s at 50 Hz";
  for (const json& m : from_late) {
    EXPECT_EQ(m, json::parse(R"({"header":{"stamp_ns":77,"frame_id":"remote"},"seq":9,)"
                             R"("position":{"x":1.0,"y":2.0,"z":3.0},"samples":[0.5,1.5,2.5],)"
                             R"("text":"from another process"})"));
  }
}

TEST_F(Bag, RecordWithFoxgloveWritesThePublishedPoseAsFoxglovesSchemas) {
  // Odometry at 50 Hz from another process (tools/introspect/test/test_publisher.cpp: the k-th at
  // stamp 2.5 s + k ms, p_W = (1.25, -2.5, 0.75 + 0.001 k), q_WB = (0.5, 0.5, -0.5, 0.5)).
  const std::string file = dir_ + "/foxglove.mcap";
  Process odom({TABV_TEST_PUBLISHER, "/fox_odom", "50", "30", "odometry"});
  ProcessResult r = tabv({"bag", "record", "/fox_odom", "/ping", "-o", file, "--duration", "2", "--wait", "10",
                          "--foxglove", "--tf-from", "/fox_odom"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("writing '/foxglove/fox_odom' (foxglove.PoseInFrame) from '/fox_odom'"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("writing '/foxglove/tf' (foxglove.FrameTransform) from '/fox_odom'"), std::string::npos)
      << r.out;

  std::string why;
  if (!mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = read_with_mcap_core(file);
  ASSERT_FALSE(f.is_null());
  std::map<std::string, std::string> schema_of;  // topic -> schema name
  for (const json& c : f.at("channels")) {
    for (const json& s : f.at("schemas")) {
      if (s.at("id") == c.at("schemaId")) schema_of[c.at("topic")] = s.at("name");
    }
  }
  EXPECT_EQ(schema_of, (std::map<std::string, std::string>{{"/fox_odom", "tabv::msgs::Odometry"},
                                                           {"/ping", "tabv::msgs::Ping"},
                                                           {"/foxglove/fox_odom", "foxglove.PoseInFrame"},
                                                           {"/foxglove/tf", "foxglove.FrameTransform"}}));
  // Foxglove's own schemas accept every message (@foxglove/schemas with ajv).
  expect_valid_foxglove(file, {"/foxglove/fox_odom", "/foxglove/tf"});
  const std::vector<json> raw = check_file(f, "/fox_odom");
  const std::vector<json> pose = check_file(f, "/foxglove/fox_odom");
  const std::vector<json> tf = check_file(f, "/foxglove/tf");
  ASSERT_GE(raw.size(), 50u) << "2 s at 50 Hz";
  ASSERT_EQ(pose.size(), raw.size());
  ASSERT_EQ(tf.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const int64_t stamp = raw[i].at("header").at("stamp_ns").get<int64_t>();
    const int64_t k = (stamp - 2500000000) / 1000000;
    ASSERT_EQ(stamp, 2500000000 + k * 1000000) << raw[i];
    const json position{{"x", 1.25}, {"y", -2.5}, {"z", 0.75 + 0.001 * static_cast<double>(k)}};
    const json orientation{{"x", 0.5}, {"y", -0.5}, {"z", 0.5}, {"w", 0.5}};
    const json time{{"sec", stamp / 1000000000}, {"nsec", stamp % 1000000000}};
    EXPECT_EQ(pose[i], (json{{"timestamp", time},
                             {"frame_id", "world"},
                             {"pose", {{"position", position}, {"orientation", orientation}}}}));
    EXPECT_EQ(tf[i], (json{{"timestamp", time},
                           {"parent_frame_id", "world"},
                           {"child_frame_id", "body"},
                           {"translation", position},
                           {"rotation", orientation}}));
  }
}

/// The samples `tabv topic echo` printed: seq -> the sample's text (YAML-like, up to "---").
std::map<long, std::string> echoed_by_seq(const std::string& out) {
  std::map<long, std::string> by_seq;
  const std::regex seq(R"(\nseq: (\d+)\n)");
  std::size_t start = 0;
  for (std::size_t end = out.find("---\n", start); end != std::string::npos; end = out.find("---\n", start)) {
    const std::string one = "\n" + out.substr(start, end - start);
    std::smatch m;
    if (std::regex_search(one, m, seq)) by_seq[std::stol(m[1])] = one.substr(1);
    start = end + 4;
  }
  return by_seq;
}

TEST_F(Bag, PlayIntoAnEmptyDomainThenEchoShowsTheRecordedFields) {
  const std::string file = dir_ + "/play.mcap";
  ASSERT_EQ(tabv({"bag", "record", "/ping", "/latched", "-o", file, "--duration", "2", "--wait", "10"}).code, 0);
  std::string why;
  if (!mcap_core_available(&why)) GTEST_SKIP() << why;
  const json f = read_with_mcap_core(file);
  ASSERT_FALSE(f.is_null());
  std::map<long, json> recorded;
  for (const json& m : check_file(f, "/ping")) recorded[m.at("seq").get<long>()] = m;
  ASSERT_FALSE(recorded.empty());

  // Another discovery tag: a domain where nothing publishes /ping but the player.
  const std::string tag = "TABV_DDS_TAG=tabv-test-bag-play-" + std::to_string(getpid());
  Process echo({"/usr/bin/env", tag, TABV_EXE, "topic", "echo", "/ping", "--count", "20", "--timeout", "60", "--wait",
                "30", "--max-elements", "0"});
  ProcessResult play = run_process({"/usr/bin/env", tag, TABV_EXE, "bag", "play", file, "--wait", "2"}, 60s);
  ASSERT_EQ(play.code, 0) << play.out;
  EXPECT_NE(play.out.find("publishing '/ping' (tabv::msgs::Ping, reliable, volatile)"), std::string::npos) << play.out;
  EXPECT_NE(play.out.find("publishing '/latched' (tabv::msgs::Ping, reliable, transient_local)"), std::string::npos)
      << play.out;
  EXPECT_NE(play.out.find("published " + std::to_string(f.at("messages").size()) + " messages on 2 topic(s)"),
            std::string::npos)
      << play.out;
  ASSERT_TRUE(echo.wait(30s)) << echo.output();
  ASSERT_EQ(echo.exit_code(), 0) << echo.output();

  const std::map<long, std::string> echoed = echoed_by_seq(echo.output());
  ASSERT_EQ(echoed.size(), 20u) << echo.output();
  for (const auto& [seq, text] : echoed) {
    ASSERT_EQ(recorded.count(seq), 1u) << "echoed seq " << seq << " was not recorded";
    const json& r = recorded.at(seq);
    // What echo prints of the played sample is what was recorded, field by field.
    std::ostringstream want;
    want << "header:\n  stamp_ns: " << r.at("header").at("stamp_ns").get<int64_t>() << "\n  frame_id: 'world'\n"
         << "seq: " << seq << "\nposition:\n";
    EXPECT_EQ(text.substr(0, want.str().size()), want.str()) << text;
    EXPECT_NE(text.find("text: '" + r.at("text").get<std::string>() + "'\n"), std::string::npos) << text;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(samples: \[([^\]]*)\])"))) << text;
    std::vector<double> samples;
    std::stringstream list(m[1].str());
    for (std::string item; std::getline(list, item, ',');) samples.push_back(std::stod(item));
    ASSERT_EQ(samples.size(), r.at("samples").size()) << text;
    for (std::size_t k = 0; k < samples.size(); ++k) EXPECT_EQ(samples[k], r.at("samples")[k].get<double>()) << text;
    for (const char* axis : {"x", "y", "z"}) {
      ASSERT_TRUE(std::regex_search(text, m, std::regex(std::string("\n  ") + axis + ": ([-0-9.e+]+)\n"))) << text;
      EXPECT_EQ(std::stod(m[1]), r.at("position").at(axis).get<double>()) << text;
    }
  }
}

TEST_F(Bag, LostSamplesAreReportedAndTheStatusIsOne) {
  // A best-effort burst against a recorder that may queue one sample: it rejects, the samples are
  // lost, and it says so; the file is still finished.
  const std::string file = dir_ + "/lossy.mcap";
  Process burst({TABV_TEST_PUBLISHER, "/burst", "100000", "5", "best_effort"});
  ProcessResult r =
      tabv({"bag", "record", "/burst", "-o", file, "--duration", "2", "--wait", "10", "--max-queued", "1"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("recording '/burst' (tabv::msgs::Ping, best_effort, volatile)"), std::string::npos) << r.out;
  EXPECT_GE(count_lines_with(r.out, "tabv bag record: '/burst': "), 1) << r.out;
  EXPECT_NE(r.out.find(" sample(s) lost: the recording is incomplete"), std::string::npos) << r.out;
  ProcessResult info = tabv({"bag", "info", file});
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("best_effort, volatile"), std::string::npos) << info.out;
}

TEST_F(Bag, BadInputExitsTwoWithOneLine) {
  const std::string missing = dir_ + "/never.mcap";
  ProcessResult r = tabv({"bag", "record", "/nope", "-o", missing, "--wait", "0.5"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("no publisher of '/nope'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(missing)) << "bad input leaves no file";

  for (const auto& [args, expected] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"bag", "record"}, "tabv bag record: give either -a"},                 // neither -a nor topics
           {{"bag", "record", "-a", "/ping"}, "tabv bag record: give either -a"},  // both
           {{"bag", "record", "/ping", "--duration", "-1"}, "tabv bag record: --duration must be positive"},
           {{"bag", "record", "/ping", "--max-queued", "0"}, "tabv bag record: --max-queued must be at least 1"},
           {{"bag", "record", "/ping", "--bogus"}, "tabv bag record: The following argument"},
           {{"bag", "info"}, "tabv bag info: file is required"},
           {{"bag", "play"}, "tabv bag play: file is required"},
           {{"bag", "play", graph_path_, "--rate", "0"}, "tabv bag play: --rate must be positive"},
           {{"bag", "play", graph_path_}, "not an MCAP file"},
           {{"bag", "record", "/ping", "--foxglove", "--trajectory-step", "0"},
            "tabv bag record: --trajectory-step must be positive"},
           {{"bag", "foxglove"}, "tabv bag foxglove: file is required"},
           {{"bag", "foxglove", graph_path_}, "not an MCAP file"},
           {{"bag", "foxglove", missing}, "tabv bag foxglove: " + missing + ": cannot open"},
           {{"bag", "nope"}, "tabv bag: "}}) {
    ProcessResult b = tabv(args);
    EXPECT_EQ(b.code, 2) << args.back() << ": " << b.out;
    EXPECT_EQ(line_count(b.out), 1) << b.out;
    EXPECT_NE(b.out.find(expected), std::string::npos) << b.out;
  }

  ProcessResult none = tabv({"bag", "info", missing});
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_EQ(line_count(none.out), 1) << none.out;
  EXPECT_NE(none.out.find(missing + ": cannot open"), std::string::npos) << none.out;

  ProcessResult yaml = tabv({"bag", "info", graph_path_});
  EXPECT_EQ(yaml.code, 2) << yaml.out;
  EXPECT_EQ(line_count(yaml.out), 1) << yaml.out;
  EXPECT_NE(yaml.out.find("not an MCAP file"), std::string::npos) << yaml.out;

  // A recording cut short (as by a full disk or a killed recorder).
  const std::string file = dir_ + "/cut.mcap";
  ASSERT_EQ(tabv({"bag", "record", "/ping", "-o", file, "--duration", "1", "--wait", "10"}).code, 0);
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size / 2);
  ProcessResult cut = tabv({"bag", "info", file});
  EXPECT_EQ(cut.code, 2) << cut.out;
  EXPECT_EQ(line_count(cut.out), 1) << cut.out;
  EXPECT_NE(cut.out.find(file + ": truncated"), std::string::npos) << cut.out;
}

}  // namespace
}  // namespace tabv::test
