// Bad arguments to the planning comparisons' command lines: bench_control --case heading-goals
// (--planner required and checked; the lemniscate-only options refused; --planner refused by the
// lemniscate cases) and bench_planning --planner. Exit status 2 and one line naming the argument;
// nothing runs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

ProcessResult run(const std::vector<std::string>& args) {
  ProcessResult r = run_process(args, 20s);
  EXPECT_FALSE(r.hung) << args[0] << " hung";
  return r;
}

void expect_error(const std::vector<std::string>& args, const std::string& expected) {
  const ProcessResult r = run(args);
  std::string cmd;
  for (const std::string& a : args) cmd += a + " ";
  EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
  EXPECT_NE(r.out.find(expected), std::string::npos) << cmd << "\noutput: " << r.out;
  EXPECT_EQ(r.out.find("running"), std::string::npos) << cmd << ": nothing may run\n" << r.out;
}

TEST(BenchControlCli, HeadingGoalsNeedsAPlanner) {
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals"}, "needs --planner proposed or previous");
}

TEST(BenchControlCli, HeadingGoalsRejectsAnUnknownPlanner) {
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals", "--planner", "bogus"}, "--planner 'bogus'");
}

TEST(BenchControlCli, HeadingGoalsRefusesTheLemniscateOptions) {
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals", "--planner", "proposed", "--controller", "nmpc"},
               "--controller does not apply to --case heading-goals");
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals", "--planner", "previous", "--mismatch", "mass=1.1"},
               "--mismatch does not apply");
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals", "--planner", "previous", "--backend", "direct"},
               "--backend");
}

TEST(BenchControlCli, PlannerOnlyAppliesToHeadingGoals) {
  expect_error({BENCH_CONTROL_EXE, "--case", "lemniscate2d", "--planner", "previous"},
               "--planner applies to --case heading-goals only");
}

TEST(BenchControlCli, BadSeedNamesTheOption) {
  expect_error({BENCH_CONTROL_EXE, "--case", "heading-goals", "--planner", "proposed", "--seed", "x"}, "--seed");
}

TEST(BenchPlanningCli, UnknownPlannerNamesTheOption) {
  expect_error({BENCH_PLANNING_EXE, "--planner", "bogus", "--trials", "1"}, "--planner");
}

}  // namespace
}  // namespace tabv::test
