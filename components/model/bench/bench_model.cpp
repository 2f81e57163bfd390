// Benchmarks of the model library's per-sample functions (Google Benchmark).
//   build/bin/bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Goals (issue 3): flatness evaluation per sample <= 2 us, one RK4 step with Jacobians <= 5 us.
#include <cmath>

#include <benchmark/benchmark.h>

#include "tabv/model/allocation.hpp"
#include "tabv/model/dynamics.hpp"
#include "tabv/model/flatness.hpp"
#include "tabv/model/trajectory.hpp"

namespace tabv::model {
namespace {

FlatOutput SampleFlatOutput(Mode mode) {
  FlatOutput f;
  f.mode = mode;
  f.p_W = Eigen::Vector3d(1.0, 2.0, mode == Mode::kAerial ? 1.5 : 0.12);
  f.v_W = Eigen::Vector3d(1.2, 0.8, mode == Mode::kAerial ? 0.3 : 0.0);
  f.a_W = Eigen::Vector3d(0.5, -0.7, mode == Mode::kAerial ? 0.4 : 0.0);
  f.j_W = Eigen::Vector3d(0.3, 0.2, -0.1);
  f.s_W = Eigen::Vector3d(-0.2, 0.1, 0.05);
  f.psi_hint_rad = 0.5;
  f.thrust_N = 4.5;
  return f;
}

void BM_FlatnessAerial(benchmark::State& state) {
  const FlatnessMap flat{VehicleParams()};
  FlatOutput f = SampleFlatOutput(Mode::kAerial);
  FlatState out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    flat.evaluate(f, &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_FlatnessAerial);

void BM_FlatnessTerrestrial(benchmark::State& state) {
  const FlatnessMap flat{VehicleParams()};
  FlatOutput f = SampleFlatOutput(Mode::kTerrestrial);
  FlatState out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f);
    flat.evaluate(f, &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_FlatnessTerrestrial);

// A 10 s terrestrial trajectory of ten 1 s pieces (the same arc repeated).
std::vector<TrajectoryPiece> TenGroundPieces(const VehicleParams& vp) {
  TrajectoryPiece ground;
  ground.duration_s = 1.0;
  ground.mode = Mode::kTerrestrial;
  ground.coeffs[0] = Eigen::Vector3d(0, 0, vp.contact_height_m());
  ground.coeffs[1] = Eigen::Vector3d(1.0, 0.2, 0.0);
  ground.coeffs[2] = Eigen::Vector3d(0.1, 0.3, 0.0);
  return std::vector<TrajectoryPiece>(10, ground);
}

// One reference sample from a trajectory: piece lookup, polynomial, heading table, thrust blend, flatness.
void BM_TrajectoryEvaluate(benchmark::State& state) {
  const VehicleParams vp;
  const std::vector<TrajectoryPiece> pieces = TenGroundPieces(vp);
  const Trajectory traj(pieces, YawPolicy::kAlongVelocity, 0.0, vp);
  TrajectorySample out;
  double t = 0.0;
  for (auto _ : state) {
    t = t + 0.0137 > 10.0 ? 0.0 : t + 0.0137;
    traj.evaluate(t, &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_TrajectoryEvaluate);

// Construction of a 10 s, 10-piece trajectory (heading table and transitions), once per new plan.
void BM_TrajectoryConstruct(benchmark::State& state) {
  const VehicleParams vp;
  const std::vector<TrajectoryPiece> pieces = TenGroundPieces(vp);
  for (auto _ : state) {
    const Trajectory traj(pieces, YawPolicy::kAlongVelocity, 0.0, vp);
    benchmark::DoNotOptimize(traj.duration_s());
  }
}
BENCHMARK(BM_TrajectoryConstruct)->Unit(benchmark::kMicrosecond);

State SampleState(Mode mode) {
  const double psi = 0.4, theta = 0.15;
  const Eigen::Vector4d q(std::cos(psi / 2) * std::cos(theta / 2), -std::sin(psi / 2) * std::sin(theta / 2),
                          std::cos(psi / 2) * std::sin(theta / 2), std::sin(psi / 2) * std::cos(theta / 2));
  return UnifiedDynamics::make_state(Eigen::Vector3d(1, 2, mode == Mode::kAerial ? 1.5 : 0.12), q,
                                     Eigen::Vector3d(1.5 * std::cos(psi), 1.5 * std::sin(psi), 0.0),
                                     Eigen::Vector3d(-std::sin(theta) * 0.3, 0.1, std::cos(theta) * 0.3));
}

template <Mode kMode>
void BM_Rk4StepWithJacobians(benchmark::State& state) {
  const UnifiedDynamics dyn{VehicleParams()};
  State x = SampleState(kMode);
  const Input u(5.0, 0.01, -0.02, 0.001);
  StateJacobian A;
  InputJacobian B;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    const State next = dyn.rk4_step(x, u, 0.07, kMode, &A, &B);
    benchmark::DoNotOptimize(next);
    benchmark::DoNotOptimize(A);
    benchmark::DoNotOptimize(B);
  }
}
BENCHMARK_TEMPLATE(BM_Rk4StepWithJacobians, Mode::kAerial);
BENCHMARK_TEMPLATE(BM_Rk4StepWithJacobians, Mode::kTerrestrial);

template <Mode kMode>
void BM_Rk4Step(benchmark::State& state) {
  const UnifiedDynamics dyn{VehicleParams()};
  State x = SampleState(kMode);
  const Input u(5.0, 0.01, -0.02, 0.001);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    const State next = dyn.rk4_step(x, u, 0.07, kMode);
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK_TEMPLATE(BM_Rk4Step, Mode::kAerial);
BENCHMARK_TEMPLATE(BM_Rk4Step, Mode::kTerrestrial);

void BM_AllocationSaturated(benchmark::State& state) {
  const Allocation alloc{VehicleParams()};
  const Eigen::Vector4d u(18.0, 0.4, -0.3, 0.1);
  AllocationResult r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(u);
    alloc.thrusts_from_wrench(u, &r);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_AllocationSaturated);

}  // namespace
}  // namespace tabv::model

BENCHMARK_MAIN();
