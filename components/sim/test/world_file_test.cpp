// World files and the forest generator: every shipped world loads; the generated forest obeys
// each of its parameters (checked geometrically); bad files fail with the file and key named.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "tabv/sim/world_file.hpp"

namespace tabv::sim {
namespace {

const std::string kWorlds = std::string(TABV_SOURCE_DIR) + "/config/worlds/";

void expect_error(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    build_world(parse_world_yaml(yaml, "bad_world.yaml"));
    FAIL() << "expected an error for:\n" << yaml;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad_world.yaml"), std::string::npos) << what;
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
  }
}

TEST(WorldFile, EveryShippedWorldLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kWorlds)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_world(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(WorldFile, ListedPrimitivesAreReadExactly) {
  const World w = load_world(kWorlds + "pillars.yaml");
  ASSERT_EQ(w.obstacles().size(), 5u);
  const Obstacle& b = w.obstacles()[1];  // second box
  EXPECT_EQ(b.shape, Obstacle::Shape::kBox);
  EXPECT_DOUBLE_EQ(b.center_xy_m.x(), 5.0);
  EXPECT_DOUBLE_EQ(b.half_size_xy_m.y(), 0.8);
  EXPECT_DOUBLE_EQ(b.yaw_rad, 0.4);
  const Obstacle& c = w.obstacles()[3];  // first cylinder
  EXPECT_EQ(c.shape, Obstacle::Shape::kCylinder);
  EXPECT_DOUBLE_EQ(c.radius_m, 0.3);
  EXPECT_DOUBLE_EQ(c.height_m, 3.0);
  EXPECT_EQ(w.name(), "pillars");
  EXPECT_DOUBLE_EQ(w.info().ceiling_m, 2.5);
  ASSERT_TRUE(w.info().goal_xy_m.has_value());
}

TEST(ForestGenerator, Forest50ObeysItsParameters) {
  const WorldFile file = parse_world_file(kWorlds + "forest50.yaml");
  ASSERT_TRUE(file.forest.has_value());
  const ForestParams& p = *file.forest;
  const World w = build_world(file);
  const WorldInfo& info = w.info();
  int pillars = 0;
  int low = 0;
  int cylinders = 0;
  int fences = 0;
  for (const Obstacle& o : w.obstacles()) {
    const Eigen::AlignedBox2d fp = o.footprint_aabb();
    EXPECT_GE(fp.min().x(), info.bounds.min_xy_m.x() - 1e-9);
    EXPECT_LE(fp.max().x(), info.bounds.max_xy_m.x() + 1e-9);
    EXPECT_GE(fp.min().y(), info.bounds.min_xy_m.y() - 1e-9);
    EXPECT_LE(fp.max().y(), info.bounds.max_xy_m.y() + 1e-9);
    if (o.kind == Obstacle::Kind::kFence) {
      ++fences;
      EXPECT_DOUBLE_EQ(o.height_m, p.fence_height_m);
      EXPECT_NEAR(fp.sizes().y(), (info.bounds.max_xy_m - info.bounds.min_xy_m).y(), 1e-9);  // full width
      continue;
    }
    ++pillars;
    const double width = o.shape == Obstacle::Shape::kBox ? 2.0 * o.half_size_xy_m.x() : 2.0 * o.radius_m;
    EXPECT_GE(width, p.pillar_width_m.min);
    EXPECT_LE(width, p.pillar_width_m.max);
    if (o.kind == Obstacle::Kind::kLowPillar) {
      ++low;
      EXPECT_GE(o.height_m, p.low_height_m.min);
      EXPECT_LE(o.height_m, p.low_height_m.max);
      EXPECT_LT(o.top_z_m(), info.ceiling_m);
    } else {
      EXPECT_EQ(o.kind, Obstacle::Kind::kTallPillar);
      EXPECT_GT(o.top_z_m(), info.ceiling_m);
    }
    cylinders += o.shape == Obstacle::Shape::kCylinder;
    // Clear discs: the vertical line through start/goal is at least clear_radius_m from it.
    for (const Eigen::Vector2d& c : {*info.start_xy_m, *info.goal_xy_m}) {
      EXPECT_GE(obstacle_signed_distance(o, {c.x(), c.y(), 0.5 * o.height_m}), p.clear_radius_m - 1e-9);
    }
  }
  const double area = (info.bounds.max_xy_m - info.bounds.min_xy_m).prod();
  EXPECT_EQ(pillars, static_cast<int>(std::lround(p.pillar_density_per_m2 * area)));
  EXPECT_EQ(fences, p.fence_count);
  // Fractions are Bernoulli draws: within 4 standard deviations.
  const double sd = std::sqrt(0.25 / pillars);
  EXPECT_NEAR(static_cast<double>(low) / pillars, p.low_pillar_fraction, 4 * sd);
  EXPECT_NEAR(static_cast<double>(cylinders) / pillars, p.cylinder_fraction, 4 * sd);
  // Minimum gap between cylinders (exact for cylinder pairs).
  const auto& obs = w.obstacles();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].shape != Obstacle::Shape::kCylinder || obs[i].kind == Obstacle::Kind::kFence) continue;
    for (std::size_t j = i + 1; j < obs.size(); ++j) {
      if (obs[j].shape != Obstacle::Shape::kCylinder) continue;
      const double gap = (obs[i].center_xy_m - obs[j].center_xy_m).norm() - obs[i].radius_m - obs[j].radius_m;
      EXPECT_GE(gap, p.min_gap_m - 1e-9);
    }
  }
}

TEST(ForestGenerator, SameSeedSameWorldOtherSeedOtherWorld) {
  const WorldFile file = parse_world_file(kWorlds + "forest20.yaml");
  const World a = build_world(file, 42);
  const World b = build_world(file, 42);
  const World c = build_world(file, 43);
  ASSERT_EQ(a.obstacles().size(), b.obstacles().size());
  for (std::size_t i = 0; i < a.obstacles().size(); ++i) {
    EXPECT_EQ(a.obstacles()[i].center_xy_m, b.obstacles()[i].center_xy_m);
    EXPECT_EQ(a.obstacles()[i].height_m, b.obstacles()[i].height_m);
  }
  bool differs = a.obstacles().size() != c.obstacles().size();
  for (std::size_t i = 0; !differs && i < a.obstacles().size(); ++i) {
    differs = a.obstacles()[i].center_xy_m != c.obstacles()[i].center_xy_m;
  }
  EXPECT_TRUE(differs);
}

TEST(WorldFile, UnknownKeysAreErrorsNamingTheKey) {
  expect_error("bounds_m: {min_xy: [0, 0], max_xy: [1, 1]}\ncolour: red\n", {"colour", "is unknown", ":2"});
  expect_error(
      "bounds_m: {min_xy: [0, 0], max_xy: [1, 1]}\nboxes:\n  - {center_xy_m: [0, 0], size_xy_m: [1, 1], height_m: 1, "
      "hight_m: 2}\n",
      {"boxes[0].hight_m", "is unknown"});
  expect_error(
      "bounds_m: {min_xy: [-10, -10], max_xy: [10, 10]}\nstart_xy_m: [-8, 0]\ngoal_xy_m: [8, 0]\nforest:\n  sed: 3\n",
      {"forest.sed", "is unknown"});
}

TEST(WorldFile, ImpossibleValuesAreErrorsNamingTheKey) {
  const std::string head =
      "bounds_m: {min_xy: [-10, -10], max_xy: [10, 10]}\nceiling_m: 2.5\n"
      "start_xy_m: [-8, 0]\ngoal_xy_m: [8, 0]\n";
  expect_error(head + "cylinders:\n  - {center_xy_m: [0, 0], radius_m: -1, height_m: 1}\n",
               {"cylinders[0].radius_m", "= -1 is below its minimum"});
  expect_error(head + "boxes:\n  - {center_xy_m: [0, 0], size_xy_m: [1, 1], height_m: 0}\n", {"boxes[0].height_m"});
  expect_error(head + "forest:\n  tall_height_m: [2.0, 4.0]\n", {"forest.tall_height_m", "ceiling_m"});
  expect_error(head + "forest:\n  low_height_m: [1.0, 3.0]\n", {"forest.low_height_m", "ceiling_m"});
  expect_error(head + "forest:\n  low_pillar_fraction: 1.5\n", {"forest.low_pillar_fraction"});
  expect_error(head + "forest:\n  pillar_width_m: [1.2, 0.8]\n", {"forest.pillar_width_m", "min"});
  expect_error(head + "forest:\n  fence_height_m: 3.0\n", {"forest.fence_height_m"});
  expect_error(head + "forest:\n  pillar_density_per_m2: 5.0\n", {"pillar_density_per_m2"});
  expect_error("bounds_m: {min_xy: [0, 0], max_xy: [-1, 1]}\n", {"bounds_m.max_xy"});
  expect_error("bounds_m: {min_xy: [0, 0], max_xy: [1, 1]}\nceiling_m: abc\n", {"ceiling_m", "number"});
  expect_error("bounds_m: {min_xy: [-10, -10], max_xy: [10, 10]}\nforest: {}\n", {"start_xy_m"});
  expect_error("ceiling_m: 2\n", {"bounds_m", "required"});
  expect_error("bounds_m: [1, 2\n", {"YAML"});
}

// Found by fuzz/fuzz_world (corpus: regression_forest_too_many_pillars.yaml): density x area
// overflowed the pillar count (std::length_error from reserve, escaping as no documented error),
// and a dense forest that cannot be placed took hours of quadratic spacing checks to give up.
TEST(WorldFile, HugeOrUnplaceableForestsFailQuickly) {
  expect_error(
      "bounds_m: {min_xy: [-1e4, -1e4], max_xy: [1e4, 1e4]}\nstart_xy_m: [-9000, 0]\ngoal_xy_m: [9000, 0]\n"
      "forest: {pillar_density_per_m2: 10, pillar_width_m: [0.001, 0.002]}\n",
      {"forest.pillar_density_per_m2", "more than 10000 pillars"});
  expect_error("bounds_m: {min_xy: [-1e300, 0], max_xy: [1e300, 1]}\n", {"bounds_m.min_xy[0]", "below its minimum"});
  expect_error(
      "bounds_m: {min_xy: [0, 0], max_xy: [1, 1]}\nboxes: [{center_xy_m: [1e6, 0], size_xy_m: [1, 1], height_m: 1}]\n",
      {"boxes[0].center_xy_m[0]", "above its maximum"});
  // 10000 pillars asked for where a few hundred fit, and 1000 on 50 x 50 m (found as a timeout):
  // errors after at most 2 x 10^7 checks, not hours.
  const auto t0 = std::chrono::steady_clock::now();
  expect_error(
      "bounds_m: {min_xy: [-50, -50], max_xy: [50, 50]}\nstart_xy_m: [-45, 0]\ngoal_xy_m: [45, 0]\n"
      "forest: {pillar_density_per_m2: 1, min_gap_m: 2}\n",
      {"placed only", "pillar_density_per_m2"});
  expect_error(
      "bounds_m: {min_xy: [-25, -25], max_xy: [25, 25]}\nstart_xy_m: [-23, -23]\ngoal_xy_m: [23, 23]\n"
      "forest: {pillar_density_per_m2: 0.4, fence_count: 0, clear_radius_m: 2.9}\n",
      {"placed only", "pillar_density_per_m2"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(WorldFile, MissingFileIsNamed) {
  try {
    load_world("/nonexistent/world.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace tabv::sim
