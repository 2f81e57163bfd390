// The recording side of the rate statistics never allocates (it runs in the control loops): a
// counting operator new (tabv::test_support) around RateStats::record, ClockLagStats::record and
// the sim clock's advances and crossing look-ups. Its own binary: no DDS threads allocate beside it.
#include <gtest/gtest.h>

#include "tabv/runtime/clock.hpp"
#include "tabv/runtime/rate_stats.hpp"
#include "tabv/testing/allocation_counter.hpp"

namespace tabv {
namespace {

TEST(RateStatsNoAllocation, RecordingAllocatesNothing) {
  RateStats rate(1'000'000);
  ClockLagStats lag;
  SimClock clock;
  testing::g_allocations = 0;
  testing::g_counting = true;
  int64_t found = 0;
  // 5 s at 1 kHz with a stall and late executions in every histogram range, windows closed.
  for (int64_t k = 0; k < 5000; ++k) {
    const int64_t t = k * 1'000'000;
    const int64_t late = k % 100 == 0 ? 50'000'000 : k % 7 == 0 ? 2'000'000'000 : 100'000;
    if (k < 1000 || k > 2500) rate.record(t, t + late, k == 2501 ? 1500 : 0);
    lag.record(t, t + late);
    clock.set(t, t + late);
    found += clock.crossing_wall_ns(t / 2);
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_GT(found, 0);
  EXPECT_EQ(rate.summary(0, 5'000'000'000).executions, 3499);  // the summary may allocate
}

}  // namespace
}  // namespace tabv
