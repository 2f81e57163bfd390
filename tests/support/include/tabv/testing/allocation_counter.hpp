#pragma once
/// Counting global operator new for "does not allocate" tests. Linking tabv::test_support into a
/// test binary replaces the global operator new/delete of that binary: while g_counting is true
/// every allocation increments g_allocations.
///
///     tabv::testing::g_allocations = 0;
///     tabv::testing::g_counting = true;
///     controller.compute(...);
///     tabv::testing::g_counting = false;
///     EXPECT_EQ(tabv::testing::g_allocations.load(), 0);
#include <atomic>

namespace tabv::testing {
extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;
}  // namespace tabv::testing
