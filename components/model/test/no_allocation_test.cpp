// The per-step functions must not allocate: counts global operator new calls around them.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>
#include "tabv/testing/allocation_counter.hpp"

#include "tabv/model/allocation.hpp"
#include "tabv/model/dynamics.hpp"
#include "tabv/model/flatness.hpp"
#include "tabv/model/trajectory.hpp"

namespace tabv::model {
using ::tabv::testing::g_allocations;
using ::tabv::testing::g_counting;
namespace {

TEST(NoAllocation, HotPathFunctionsDoNotAllocate) {
  const VehicleParams vp;
  const UnifiedDynamics dyn(vp);
  const Allocation alloc(vp);
  const FlatnessMap flat(vp);
  TrajectoryPiece ground;
  ground.duration_s = 1.0;
  ground.mode = Mode::kTerrestrial;
  ground.coeffs[0] = Eigen::Vector3d(0, 0, vp.contact_height_m());
  ground.coeffs[3] = Eigen::Vector3d(1, 0, 0);  // starts at rest: exercises the heading hold
  TrajectoryPiece air = ground;
  air.mode = Mode::kAerial;
  const Trajectory traj({ground, air}, YawPolicy::kAlongVelocity, 0.0, vp);

  State x = UnifiedDynamics::make_state(Eigen::Vector3d(0, 0, 0.12), Eigen::Vector4d(1, 0, 0, 0),
                                        Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0.1));
  const Input u(5.0, 0.01, 0.0, 0.001);
  StateJacobian A, Ac;
  InputJacobian B, Bc;
  FlatOutput fo;
  fo.v_W = Eigen::Vector3d(1, 0.5, 0);
  FlatState fs;
  TrajectorySample sample;
  AllocationResult ar;
  double sink = 0.0;

  g_counting = true;
  const long before = g_allocations.load();
  for (Mode mode : {Mode::kTerrestrial, Mode::kAerial}) {
    x = dyn.rk4_step(x, u, 0.01, mode, &A, &B);
    x = dyn.rk4_step(x, u, 0.01, mode);
    sink += dyn.derivative(x, u, mode, &Ac, &Bc)[0] + dyn.derivative(x, u, mode)[0];
    sink += dyn.normal_force_N(x, u);
    fo.mode = mode;
    flat.evaluate(fo, &fs);
    sink += fs.u[0];
  }
  for (double t : {0.0, 0.01, 0.5, 1.0, 1.5, 3.0}) {
    traj.evaluate(t, &sample);
    sink += sample.ref.u[0];
  }
  alloc.thrusts_from_wrench(Eigen::Vector4d(30.0, 1.0, 1.0, 1.0), &ar);
  sink += ar.thrusts_N[0];
  const long after = g_allocations.load();
  g_counting = false;
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace tabv::model
