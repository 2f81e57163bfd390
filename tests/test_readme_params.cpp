// Each component README's params table is exactly what `tabv params LIB --markdown` prints, so the
// two cannot drift. The block sits between these lines in the README:
//   <!-- tabv params LIB --markdown (generated; ...) -->
//   ...table...
//   <!-- end tabv params -->
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "process.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_table(const std::string& readme, const std::string& library) {
  const std::string text = read(std::string(TABV_SOURCE_DIR) + "/" + readme);
  const std::string begin = "<!-- tabv params " + library + " --markdown";
  const std::size_t a = text.find(begin);
  ASSERT_NE(a, std::string::npos) << readme << " has no params block for " << library;
  const std::size_t body = text.find('\n', a) + 1;
  const std::size_t end = text.find("<!-- end tabv params -->", body);
  ASSERT_NE(end, std::string::npos) << readme << ": the block of " << library << " is not closed";
  Process p({TABV_EXE, "params", library, "--markdown"});
  ASSERT_TRUE(p.wait(20s));
  ASSERT_EQ(p.exit_code(), 0) << p.output();
  EXPECT_EQ(text.substr(body, end - body), p.output())
      << readme << " is out of date: run `bash tools/readme_params.sh` (it writes `tabv params " << library
      << " --markdown` into the block)";
}

TEST(ReadmeParams, EachComponentReadmeMatchesTabvParams) {
  expect_table("components/sim/README.md", "tabv_sim_component");
  expect_table("components/nmpc/README.md", "tabv_nmpc_component");
  expect_table("components/indi/README.md", "tabv_indi_component");
  expect_table("components/baseline/README.md", "tabv_cascaded_component");
  expect_table("components/mission/README.md", "tabv_trajectory_player");
  expect_table("components/mission/README.md", "tabv_mission_component");
  expect_table("components/mapping/README.md", "tabv_mapping_component");
  expect_table("components/planner/README.md", "tabv_planner_component");
}

}  // namespace
}  // namespace tabv::test
