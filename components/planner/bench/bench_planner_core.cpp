// Timings of the planner core on the scenario worlds: front end, back end, the whole facade, and
// the MINCO cost + gradient against the number of pieces (linear in M).
//   build/bin/bench_planner_core --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>

#include "tabv/planner/planner.hpp"
#include "tabv/planner/scenarios.hpp"

namespace tabv::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Worlds: 0 fence, 1 low wall, 2 goal behind (open), 3 random forest with a fence (20 m, seed 1).
// state.range(1) = 1 reads the world through a SampledField (0.1 m grid, trilinear), as an ESDF is read.
struct Scenario {
  std::unique_ptr<PrimitiveField> primitives;
  std::unique_ptr<SampledField> sampled;
  const DistanceField* world = nullptr;
  StartState start;
  Goal goal;
};

Scenario Make(int which, bool sampled) {
  Scenario s;
  s.primitives = std::make_unique<PrimitiveField>(which == 0   ? fence_world()
                                                  : which == 1 ? low_wall_world()
                                                  : which == 2 ? open_world()
                                                               : random_forest_world(1));
  s.world = s.primitives.get();
  if (sampled) {
    s.sampled = std::make_unique<SampledField>(*s.primitives, 0.1);
    s.world = s.sampled.get();
  }
  s.goal.p_W = which == 2 ? Eigen::Vector3d(-3, 0, 0) : Eigen::Vector3d(which == 0 ? 10 : 8, 0, 0);
  s.goal.heading_rad = which == 2 ? kPi : 0.0;
  if (which == 3) {
    s.start.p_W = Eigen::Vector3d(1, 0, 0);
    s.goal.p_W = Eigen::Vector3d(19, 0, 0);
  }
  return s;
}

std::string Name(const benchmark::State& state) {
  const char* names[] = {"fence", "low_wall", "goal_behind", "forest20"};
  return std::string(names[state.range(0)]) + (state.range(1) ? " sampled" : " analytic");
}

void BM_Search(benchmark::State& state) {
  const Scenario s = Make(static_cast<int>(state.range(0)), state.range(1) != 0);
  const KinodynamicSearch search{SearchParams(), PlannerLimits(), model::VehicleParams()};
  int nodes = 0;
  for (auto _ : state) {
    const SearchSummary summary = search.Search(s.start, s.goal, s.world);
    if (!summary.ok()) state.SkipWithError("search failed");
    nodes = summary.expanded_nodes;
  }
  state.counters["expanded"] = nodes;
  state.SetLabel(Name(state));
}

// Attempt-0 refinement of the scenario's search path.
void BM_Refine(benchmark::State& state) {
  const Scenario s = Make(static_cast<int>(state.range(0)), state.range(1) != 0);
  const model::VehicleParams vehicle;
  const KinodynamicSearch search(SearchParams(), PlannerLimits(), vehicle);
  const SearchSummary path = search.Search(s.start, s.goal, s.world);
  if (!path.ok()) {
    state.SkipWithError("search failed");
    return;
  }
  const MincoRefiner refiner(RefinerOptions(), PlannerLimits(), vehicle);
  const std::vector<RefinerProblem> problems = make_refiner_problems(
      path.path, s.start, s.goal, refiner.ground_body_height_m(), RefinerOptions().rest_accel_mps2, 1.0);
  int iterations = 0;
  for (auto _ : state) {
    iterations = 0;
    for (const RefinerProblem& pb : problems) {
      RefinerResult result;
      RefinerSummary summary;
      refiner.Refine(pb, *s.world, &result, &summary);
      iterations += summary.iterations;
    }
  }
  state.counters["iterations"] = iterations;
  state.counters["pieces"] = static_cast<double>(path.path.size() - 1);
  state.SetLabel(Name(state));
}

void BM_Plan(benchmark::State& state) {
  const Scenario s = Make(static_cast<int>(state.range(0)), state.range(1) != 0);
  const Planner planner{PlannerLimits(), SearchParams(), RefinerOptions(),
                        VerifyParams(),  RetryParams(),  model::VehicleParams()};
  int attempts = 0;
  for (auto _ : state) {
    const PlanResult r = planner.Plan(s.start, s.goal, s.world);
    if (!r.ok()) state.SkipWithError("plan failed");
    attempts = r.attempts;
  }
  state.counters["attempts"] = attempts;
  state.SetLabel(Name(state));
}

// One cost + gradient evaluation on an M-piece wiggly terrestrial line with kappa = 16.
void BM_CostGradient(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  PrimitiveField world(Eigen::AlignedBox3d(Eigen::Vector3d(-1, -5, 0), Eigen::Vector3d(m + 1.0, 5, 3)));
  // A fixed number of obstacles, so that only the MINCO part grows with M.
  for (int k = 0; k < 8; ++k) world.add_cylinder({Eigen::Vector2d(m * (k + 0.5) / 8.0, 0.6), 0.3, 0.0, 2.0});
  RefinerProblem pb;
  pb.head.col(0) = Eigen::Vector3d(0, 0, 0.12);
  pb.tail.col(0) = Eigen::Vector3d(m, 0, 0.12);
  pb.waypoints.resize(3, m - 1);
  for (int i = 0; i < m - 1; ++i) pb.waypoints.col(i) = Eigen::Vector3d(i + 1.0, 0.3 * std::sin(i), 0.12);
  pb.durations = Eigen::VectorXd::Constant(m, 0.6);
  pb.modes.assign(static_cast<std::size_t>(m), Mode::kTerrestrial);
  pb.directions.assign(static_cast<std::size_t>(m), 1);
  TrajectoryCost cost(RefinerOptions(), PlannerLimits(), 0.12, &world, pb);
  Eigen::Matrix3Xd gq;
  Eigen::VectorXd gT;
  for (auto _ : state) benchmark::DoNotOptimize(cost.evaluate(pb.waypoints, pb.durations, &gq, &gT));
  state.SetComplexityN(m);
}

BENCHMARK(BM_Search)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refine)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostGradient)->RangeMultiplier(2)->Range(8, 256)->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN);

}  // namespace
}  // namespace tabv::planner

BENCHMARK_MAIN();
