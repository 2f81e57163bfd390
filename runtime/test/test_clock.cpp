#include <gtest/gtest.h>

#include <chrono>

#include "tabv/runtime/clock.hpp"

namespace tabv {
namespace {

TEST(Clock, WallClockFollowsSystemTime) {
  WallClock c;
  const int64_t sys =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(static_cast<double>(c.now_ns()), static_cast<double>(sys), 5e7);
  EXPECT_EQ(c.type(), ClockType::kWall);
}

TEST(Clock, SimClockNeverGoesBackAndNotifies) {
  SimClock c;
  EXPECT_FALSE(c.started());
  int calls = 0;
  int id = c.add_observer([&] { ++calls; });
  EXPECT_TRUE(c.set(1000));
  EXPECT_TRUE(c.started());
  EXPECT_EQ(c.now_ns(), 1000);
  EXPECT_FALSE(c.set(999));
  EXPECT_EQ(c.now_ns(), 1000);
  EXPECT_TRUE(c.set(2000));
  EXPECT_EQ(calls, 2);
  c.remove_observer(id);
  c.set(3000);
  EXPECT_EQ(calls, 2);
  EXPECT_DOUBLE_EQ(c.now_s(), 3e-6);
}

}  // namespace
}  // namespace tabv
