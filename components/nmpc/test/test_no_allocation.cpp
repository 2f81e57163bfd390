// compute() and prepare() must not allocate: a counting global operator new (this test binary
// only) checks it over closed-loop ticks in both modes, including fallbacks.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>
#include "tabv/testing/allocation_counter.hpp"

#include "tabv/nmpc/closed_loop.hpp"
#include "tabv/nmpc/controller.hpp"
#include "tabv/nmpc/scenarios.hpp"
#include "tabv/nmpc/trajectory_reference.hpp"

namespace tabv {
using ::tabv::testing::g_allocations;
using ::tabv::testing::g_counting;
namespace nmpc {
namespace {

void RunTicks(Controller* controller, ModelPlant* plant, double t0, int ticks, bool corrupt, long* allocations) {
  const double period = 1.0 / controller->params().control_rate_hz;
  for (int k = 0; k < ticks; ++k) {
    const double t = t0 + k * period;
    StateEstimate est{plant->state(), t, plant->mode()};
    if (corrupt && k % 7 == 3) est.x(0) = std::numeric_limits<double>::quiet_NaN();
    if (corrupt && k % 11 == 5) est.stamp_s = t - 1.0;  // stale
    ControlSummary summary;
    g_allocations = 0;
    g_counting = true;
    const Command command = controller->compute(est, t, &summary);
    controller->prepare(t + period);
    g_counting = false;
    *allocations += g_allocations;
    plant->Step(command.rotor_thrusts_N, period);
  }
}

TEST(NmpcNoAllocation, ComputeAndPrepareDoNotAllocate) {
  // The counter itself works.
  g_allocations = 0;
  g_counting = true;
  auto* probe = new int(3);
  g_counting = false;
  delete probe;
  ASSERT_EQ(g_allocations, 1);

  const model::VehicleParams vehicle;
  for (model::Mode mode : {model::Mode::kAerial, model::Mode::kTerrestrial}) {
    auto reference = std::make_shared<TrajectoryReference>(MakeLemniscate(LemniscateOptions(), mode, vehicle), 0.0);
    Controller controller(NmpcParams(), vehicle);
    controller.set_reference(reference);
    ReferencePoint start;
    reference->Evaluate(0.0, &start);
    ModelPlant plant(controller.dynamics(), start.x, mode);
    long allocations = 0;
    RunTicks(&controller, &plant, 0.0, 400, false, &allocations);
    EXPECT_EQ(allocations, 0) << model::ToString(mode);
    RunTicks(&controller, &plant, 2.0, 200, true, &allocations);  // with fallbacks
    EXPECT_EQ(allocations, 0) << model::ToString(mode) << " with failures";
  }
}

}  // namespace
}  // namespace nmpc
}  // namespace tabv
