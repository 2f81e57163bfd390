// The planning benchmark harness (tabv bench planning) on a few trials of a small seeded forest with a
// fence: the JSON has the fields of issue 12 and they are consistent (counts add up, rates in range),
// the dump replays (world + trajectory), the independent check rejects a trajectory through an
// obstacle, the previous planner runs beside the proposed one, and an unknown planner is refused. No timing assertions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tabv/bench/planning.hpp"
#include "tabv/config/error.hpp"

namespace tabv::test {
namespace {

// 20 x 14 m, sparse pillars (low and tall) and one full-width fence.
const char* kSmallForest = R"(
name: forest_small
bounds_m: {min_xy: [-10, -7], max_xy: [10, 7]}
ceiling_m: 2.5
start_xy_m: [-8.5, 0]
goal_xy_m: [8.5, 0]
forest:
  seed: 1
  pillar_density_per_m2: 0.03
  pillar_width_m: [0.6, 0.9]
  low_pillar_fraction: 0.4
  low_height_m: [0.8, 1.2]
  tall_height_m: [3.5, 4.0]
  fence_count: 1
  fence_height_m: 1.0
  clear_radius_m: 2.0
  min_gap_m: 1.0
)";

bench::PlanningOptions SmallRun(int trials) {
  bench::PlanningOptions o;
  o.world = sim::parse_world_yaml(kSmallForest, "forest_small.yaml");
  o.trials = trials;
  o.seed = 7;
  o.esdf_resolution_m = 0.2;
  return o;
}

TEST(BenchPlanning, JsonFieldsExistAndAreConsistent) {
  bench::PlanningOptions o = SmallRun(4);
  const std::string dump = std::string(TABV_BINARY_DIR) + "/bench_planning_test_dump";
  std::filesystem::remove_all(dump);
  o.dump_dir = dump;
  int progress_calls = 0;
  o.progress = [&](int, int n, const bench::PlanningTrial&) {
    EXPECT_EQ(n, 4);
    ++progress_calls;
  };
  const bench::PlanningResult r = bench::run_planning(o);
  EXPECT_EQ(progress_calls, 4);
  const nlohmann::json j = bench::to_json(r);
  std::printf("bench planning (small forest): %s\n",
              [&] {
                nlohmann::json k = j;
                k.erase("per_trial");
                return k.dump();
              }()
                  .c_str());
  for (const char* key : {"trials", "success_rate", "mean_length_m", "mean_flight_fraction", "frontend_ms",
                          "backend_ms", "total_ms", "infeasible", "collisions", "left_map", "failures", "per_trial"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"frontend_ms", "backend_ms", "total_ms"}) {
    for (const char* s : {"mean", "median", "p95"}) {
      ASSERT_TRUE(j[key].contains(s)) << key << "." << s;
      EXPECT_GE(j[key][s].get<double>(), 0.0) << key << "." << s;
    }
    EXPECT_LE(j[key]["median"].get<double>(), j[key]["p95"].get<double>()) << key;
  }
  EXPECT_EQ(j["trials"].get<int>(), 4);
  const double rate = j["success_rate"].get<double>();
  EXPECT_GE(rate, 0.0);
  EXPECT_LE(rate, 1.0);
  int failed = 0;
  for (const auto& [kind, count] : j["failures"].items()) {
    EXPECT_FALSE(kind.empty());
    EXPECT_GT(count.get<int>(), 0);
    failed += count.get<int>();
  }
  const int successes = j["successes"].get<int>();
  EXPECT_EQ(successes + failed, 4);
  EXPECT_NEAR(rate, successes / 4.0, 1e-12);
  EXPECT_LE(j["collisions"].get<int>() + j["infeasible"].get<int>(), 4 * 2);
  ASSERT_EQ(j["per_trial"].size(), 4u);
  int per_trial_ok = 0;
  for (const auto& t : j["per_trial"]) {
    per_trial_ok += t["success"].get<bool>() ? 1 : 0;
    EXPECT_EQ(t["success"].get<bool>(), t["failure"].get<std::string>().empty());
  }
  EXPECT_EQ(per_trial_ok, successes);
  if (successes > 0) {
    EXPECT_GT(j["mean_length_m"].get<double>(), 17.0 - 0.5);  // at least the straight line (17 m)
    EXPECT_GT(j["mean_flight_fraction"].get<double>(), 0.0);  // the fence must be flown over
    EXPECT_LE(j["mean_flight_fraction"].get<double>(), 1.0);
  }

  // The dump: one file per trial with the world's obstacles and the trajectory's pieces.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dump)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 4);
  for (const bench::PlanningTrial& t : r.trials) {
    char name[64];
    std::snprintf(name, sizeof name, "/trial_%04d_seed_%llu.json", t.index, static_cast<unsigned long long>(t.seed));
    std::ifstream f(dump + name);
    ASSERT_TRUE(f) << name;
    const nlohmann::json d = nlohmann::json::parse(f);
    EXPECT_EQ(d["world"]["seed"].get<std::uint64_t>(), t.seed);
    const sim::World world = bench::trial_world(r, t.index);
    EXPECT_EQ(d["world"]["obstacles"].size(), world.obstacles().size());
    bool fence = false;
    for (const auto& ob : d["world"]["obstacles"]) fence = fence || ob["kind"] == "fence";
    EXPECT_TRUE(fence);
    if (t.trajectory) {
      EXPECT_EQ(d["trajectory"]["pieces"].size(), t.trajectory->num_pieces());
    } else {
      EXPECT_TRUE(d["trajectory"].is_null());
    }
  }

  // The SVG of a trial renders the obstacles and, if there is one, the trajectory.
  const std::string svg = bench::trial_svg(bench::trial_world(r, 0), r.trials[0]);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("#ff8f00"), std::string::npos) << "the fence";
}

TEST(BenchPlanning, IndependentCheckRejectsACollision) {
  // One straight terrestrial piece through a pillar standing in its way.
  sim::WorldInfo info;
  info.bounds.min_xy_m = Eigen::Vector2d(-5, -5);
  info.bounds.max_xy_m = Eigen::Vector2d(5, 5);
  const sim::World world(info, {sim::Obstacle::cylinder(Eigen::Vector2d(0, 0), 0.5, 4.0)});
  bench::CheckParams p;
  p.ground_body_height_m = 0.12;
  model::TrajectoryPiece piece;
  piece.mode = model::Mode::kTerrestrial;
  piece.duration_s = 5.0;
  piece.coeffs[0] = Eigen::Vector3d(-3, 0, 0.12);
  piece.coeffs[1] = Eigen::Vector3d(1.2, 0, 0);  // 1.2 m/s along x for 5 s
  const model::Trajectory through({piece}, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const bench::TrajectoryCheck c = bench::check_trajectory(through, world, p);
  EXPECT_FALSE(c.ok);
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.reason, "collision");
  EXPECT_NEAR(c.length_m, 6.0, 1e-6);

  // The same line 2 m aside is clear; beyond the map it is flagged (a failure only with strict_map);
  // too fast is infeasible.
  piece.coeffs[0] = Eigen::Vector3d(-3, 2, 0.12);
  const model::Trajectory aside({piece}, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const bench::TrajectoryCheck a = bench::check_trajectory(aside, world, p);
  EXPECT_TRUE(a.ok) << a.detail;
  EXPECT_FALSE(a.left_map);
  piece.coeffs[1] = Eigen::Vector3d(1.8, 0, 0);  // to x = 6, past the bound at 5
  const model::Trajectory out({piece}, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const bench::TrajectoryCheck o = bench::check_trajectory(out, world, p);
  EXPECT_TRUE(o.ok) << o.detail;
  EXPECT_TRUE(o.left_map);
  EXPECT_NEAR(o.max_map_excursion_m, 1.0, 1e-6);
  p.strict_map = true;
  const bench::TrajectoryCheck os = bench::check_trajectory(out, world, p);
  EXPECT_FALSE(os.ok);
  EXPECT_EQ(os.reason, "out_of_map");
  p.strict_map = false;
  piece.coeffs[1] = Eigen::Vector3d(2.2, 0, 0);
  piece.duration_s = 2.0;
  const model::Trajectory fast({piece}, model::YawPolicy::kAlongVelocity, 0.0, model::VehicleParams());
  const bench::TrajectoryCheck f = bench::check_trajectory(fast, world, p);
  EXPECT_FALSE(f.ok);
  EXPECT_TRUE(f.infeasible);
  EXPECT_EQ(f.reason, "speed");
}

TEST(BenchPlanning, PreviousPlannerRunsBesideTheProposedOnTheSameTrials) {
  bench::PlanningOptions o = SmallRun(2);
  o.planner = "previous";
  const bench::PlanningResult r = bench::run_planning(o);
  ASSERT_EQ(r.trials.size(), 2u);
  ASSERT_TRUE(r.comparison);
  ASSERT_EQ(r.comparison->trials.size(), 2u);
  EXPECT_EQ(r.comparison->options.planner, "proposed");
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(r.trials[k].seed, r.comparison->trials[k].seed);  // the same worlds
    // Failures and successes add up per planner.
  }
  for (const bench::PlanningResult* run : std::vector<const bench::PlanningResult*>{&r, r.comparison.get()}) {
    int failed = 0;
    for (const auto& [kind, count] : run->failures) failed += count;
    EXPECT_EQ(run->successes + failed, 2);
  }
  const nlohmann::json j = bench::to_json(r);
  EXPECT_EQ(j["planner"], "previous");
  ASSERT_TRUE(j.contains("proposed"));
  EXPECT_EQ(j["proposed"]["planner"], "proposed");
  EXPECT_EQ(j["proposed"]["trials"], 2);
  EXPECT_FALSE(j["proposed"].contains("per_trial"));
  const std::string table = bench::summary_table(r);
  EXPECT_NE(table.find("| previous (2 trials) | proposed (2 trials) | paper"), std::string::npos) << table;
  o.compare_with_proposed = false;
  EXPECT_FALSE(bench::run_planning(o).comparison);
}

TEST(BenchPlanning, UnknownPlannerIsRefusedByName) {
  bench::PlanningOptions o = SmallRun(1);
  o.planner = "bogus";
  try {
    bench::run_planning(o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--planner 'bogus'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tabv::test
