// The navigation run report renders in a real browser (Debian's chromium, headless, installed by
// tools/setup.sh): the page loads without console errors and its DOM holds the map with the
// obstacles and the path by mode, and the altitude, speed and tracking plots.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.hpp"
#include "tabv/bench/navigation.hpp"

namespace tabv::test {
namespace {

using namespace std::chrono_literals;

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(c)) return c;
  }
  return "";
}

bench::NavigationResult synthetic_run() {
  bench::NavigationResult r;
  r.success = true;
  r.goals_reached = r.goals_total = 1;
  r.bounds_min_xy_m = Eigen::Vector2d(-10, -6);
  r.bounds_max_xy_m = Eigen::Vector2d(10, 6);
  r.obstacles.push_back(
      sim::Obstacle::box(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.2, 12), 1.0, 0.0, 0.0, sim::Obstacle::Kind::kFence));
  r.obstacles.push_back(sim::Obstacle::cylinder(Eigen::Vector2d(-3, -2.5), 0.5, 3.0));
  for (int i = 0; i <= 160; ++i) {  // drive, fly over the fence, drive
    const double x = -8.0 + 0.1 * i;
    const bool air = std::abs(x) < 2.0;
    r.path.push_back({0.1 * i, Eigen::Vector3d(x, 0.2 * std::sin(x), air ? 1.5 : 0.12), 1.0, air, 0.05});
  }
  r.mapped_voxels.push_back(Eigen::Vector3d(-0.05, 1.0, 0.5));
  bench::PlannedTrajectory t;
  t.points = {Eigen::Vector3d(-8, 0, 0.12), Eigen::Vector3d(8, 0, 0.12)};
  t.aerial = {false, false};
  r.trajectories.push_back(t);
  return r;
}

TEST(Report, RendersInHeadlessChromiumWithThePath) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (tools/setup.sh installs it)";
  const std::string dir = std::string(TABV_BINARY_DIR) + "/report_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string html = dir + "/report.html";
  std::ofstream(html) << bench::html_report(synthetic_run());
  // The DOM after loading, and the browser's log (console messages appear as "CONSOLE(...)").
  Process p({browser, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
             "--user-data-dir=" + dir + "/profile", "--dump-dom", "file://" + html});
  ASSERT_TRUE(p.wait(90s)) << "chromium hung";
  const std::string out = p.output();
  EXPECT_EQ(p.exit_code(), 0) << out.substr(0, 2000);
  EXPECT_EQ(out.find("CONSOLE"), std::string::npos) << "the page logged to the console:\n" << out.substr(0, 2000);
  EXPECT_EQ(out.find("Uncaught"), std::string::npos) << out.substr(0, 2000);
  EXPECT_NE(out.find("<svg id=\"map\""), std::string::npos);
  EXPECT_NE(out.find("class=\"path\""), std::string::npos) << "no path drawn";
  EXPECT_NE(out.find("stroke=\"#e63946\""), std::string::npos) << "no flying part drawn";
  EXPECT_NE(out.find("stroke=\"#1d3557\""), std::string::npos) << "no driving part drawn";
  EXPECT_NE(out.find("class=\"obstacle\""), std::string::npos);
  EXPECT_NE(out.find("class=\"voxel\""), std::string::npos);
  EXPECT_NE(out.find("<svg id=\"altitude\""), std::string::npos);
  EXPECT_NE(out.find("<svg id=\"tracking\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tabv::test
