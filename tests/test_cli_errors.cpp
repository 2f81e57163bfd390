// Bad input to `tabv`: exit status 2, one clear line naming the fault, no core dump, no hang.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

ProcessResult run_tabv(const std::vector<std::string>& args) {
  isolate_dds();
  std::vector<std::string> all{TABV_EXE};
  all.insert(all.end(), args.begin(), args.end());
  ProcessResult r = run_process(all, 20s);
  EXPECT_FALSE(r.hung) << "tabv hung";
  return r;
}

std::string write_graph(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/tabv_cli_" + std::to_string(getpid()) + "_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// Runs a graph file that must fail; checks the single error line.
void expect_graph_error(const std::string& name, const std::string& text, const std::string& expected_part) {
  const std::string path = write_graph(name, text);
  ProcessResult r = run_tabv({"run", path, "--duration", "1"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(r.core);
  std::string first_line = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "more than one line:\n" << r.out;
  EXPECT_EQ(first_line.rfind("tabv: error: " + path + ":", 0), 0u) << first_line;
  EXPECT_NE(first_line.find(expected_part), std::string::npos) << first_line;
  std::remove(path.c_str());
}

TEST(CliErrors, MalformedYaml) {
  expect_graph_error("malformed", "components:\n  - name: a\n    library: [x\n", "YAML syntax error");
}

TEST(CliErrors, UnknownLibrary) {
  expect_graph_error("unknown_lib", "components:\n  - {name: a, library: no_such_lib}\n",
                     "component '/a': library 'no_such_lib' not found");
}

TEST(CliErrors, LibraryWithoutRegistrationSymbol) {
  expect_graph_error("no_symbol", "components:\n  - {name: a, library: tabv_test_no_symbol}\n",
                     "is not a tabv component library");
}

TEST(CliErrors, AbiVersionMismatch) {
  expect_graph_error("bad_abi", "components:\n  - {name: a, library: tabv_test_bad_abi}\n",
                     "was built for component ABI version 999");
}

TEST(CliErrors, UnknownParamKey) {
  expect_graph_error("unknown_param", "components:\n  - {name: t, library: tabv_example_talker, params: {rat_hz: 1}}\n",
                     "component '/t': param 'rat_hz' is unknown");
}

TEST(CliErrors, ParamOfWrongType) {
  expect_graph_error("wrong_type", "components:\n  - {name: t, library: tabv_example_talker, params: {rate_hz: [1]}}\n",
                     "param 'rate_hz' expects a number, got a list");
}

TEST(CliErrors, DuplicateComponentName) {
  expect_graph_error(
      "duplicate",
      "components:\n  - {name: t, library: tabv_example_talker}\n  - {name: t, library: tabv_example_talker}\n",
      "duplicate component name '/t'");
}

TEST(CliErrors, TwoTypesOnOneTopic) {
  const std::string path = write_graph(
      "two_types",
      "components:\n  - {name: t, library: tabv_example_talker}\n  - {name: o, library: tabv_test_odom_pub}\n");
  ProcessResult r = run_tabv({"run", path});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "tabv: error: graph " + path + ": topic '/ping' has two types: component '/t' (" + path +
                       ":2) publishes tabv::msgs::Ping (port 'ping'), but component '/o' (" + path +
                       ":3) publishes tabv::msgs::Odometry (port 'ping')\n");
  std::remove(path.c_str());
}

TEST(CliErrors, BadCommandLine) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "/nonexistent.yaml"}, {"run"}, {"frobnicate"}, {"run", "x", "--domain", "999"}, {}}) {
    ProcessResult r = run_tabv(args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_FALSE(r.core);
  }
}

// --plant: a navigation graph's option only, one of two names; a plant whose odometry latency is not
// INDI's lockstep_odometry_latency_s is refused before the graph runs (the run would depend on
// thread timing).
TEST(CliErrors, PlantOption) {
  const std::string nav = std::string(TABV_SOURCE_DIR) + "/config/navigation.yaml";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", nav, "--plant", "bogus"},
           {"run", std::string(TABV_SOURCE_DIR) + "/config/graphs/hover.yaml", "--plant", "ideal"}}) {
    ProcessResult r = run_tabv(args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("plant"), std::string::npos) << r.out;
  }
  std::ostringstream read;
  read << std::ifstream(nav).rdbuf();
  std::string text = read.str();
  const std::string from = "      plant: realistic\n";
  ASSERT_NE(text.find(from), std::string::npos) << "config/navigation.yaml no longer sets the realistic plant";
  text.replace(text.find(from), from.size(), "      plant: ideal\n");
  const std::string path = write_graph("plant_mismatch", text);
  ProcessResult r = run_tabv({"run", path, "--world", std::string(TABV_SOURCE_DIR) + "/config/worlds/forest20.yaml",
                              "--goals", std::string(TABV_SOURCE_DIR) + "/config/goals/forest20.yaml"});
  std::remove(path.c_str());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("component 'indi': lockstep_odometry_latency_s is 0.01 s but the simulator's ideal plant "
                       "delivers odometry 0 s late"),
            std::string::npos)
      << r.out;
}

TEST(CliErrors, HelpOnEveryLevel) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"run", "--help"}}) {
    ProcessResult r = run_tabv(args);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace tabv::test
