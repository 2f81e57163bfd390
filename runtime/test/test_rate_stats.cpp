// Rate statistics (tabv/runtime/rate_stats.hpp) against hand-computed figures from fake times, the
// sim clock's crossing times, and the executor's records of timers and declared loops.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "plugins/probe.hpp"
#include "tabv/runtime/dds.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/graph.hpp"
#include "tabv/runtime/rate_stats.hpp"
#include "test_util.hpp"

namespace tabv {
namespace {

using namespace std::chrono_literals;
constexpr int64_t kMs = 1'000'000;
constexpr int64_t kUs = 1'000;

TEST(RateStats, LatenessMissedPeriodsAndWindowsOfAKnownRun) {
  // 1 kHz, 3000 executions due at k ms, each started 105 us late, except k = 1500 (0.7 ms late)
  // and k = 2000, which starts 0.2 ms early (lateness 0); k = 2500 skipped 2 periods.
  RateStats s(1 * kMs);
  EXPECT_EQ(s.window_ns(), 1000 * kMs);
  for (int64_t k = 0; k < 3000; ++k) {
    const int64_t due = k * kMs;
    int64_t start = due + 105 * kUs;
    if (k == 1500) start = due + 700 * kUs;
    if (k == 2000) start = due - 200 * kUs;
    s.record(due, start, k == 2500 ? 2 : 0);
  }
  // Windows from the first start (0.105 ms), 1 s each: k 0-999, 1000-2000 (k = 2000 starts at
  // 1999.8 ms), 2001-2999 (the last start, 2999.105 ms, is in the third): 1000, 1001, 999. At
  // 3000.105 ms all three are complete; at 3000.0 ms two.
  const RateSummary all = s.summary(0, 3000 * kMs + 105 * kUs);
  EXPECT_DOUBLE_EQ(all.nominal_hz, 1000.0);
  EXPECT_DOUBLE_EQ(all.window_s, 1.0);
  EXPECT_EQ(all.executions, 3000);
  EXPECT_EQ(all.missed_periods, 2);
  EXPECT_EQ(all.full_windows, 3);
  EXPECT_DOUBLE_EQ(all.median_window_hz, 1000.0);
  EXPECT_DOUBLE_EQ(all.worst_window_hz, 999.0);
  EXPECT_DOUBLE_EQ(all.worst_lateness_s, 700e-6);
  // p99: the 2970th smallest of 3000 is a 105 us one, in the bin [100, 110) us (1 % of a period
  // each): its upper edge.
  EXPECT_NEAR(all.p99_lateness_s, 110e-6, 1e-12);
  // mean: 2999 intervals from 0.105 ms to 2999.105 ms.
  EXPECT_NEAR(all.mean_hz, 2999.0 / 2.999, 1e-9);
  EXPECT_EQ(all.verdict, RateVerdict::kNotKept);  // the missed periods
  EXPECT_EQ(all.reason, "2 missed period(s)");
  EXPECT_EQ(s.summary(0, 3000 * kMs).full_windows, 2);
}

TEST(RateStats, AStallShowsAsEmptyWindows) {
  // 1 kHz from 0 to 999 ms, nothing until 3500 ms, then on to 4999 ms. Windows from 0: 1000, 0, 0,
  // 500, 1000 executions.
  RateStats s(1 * kMs);
  for (int64_t k = 0; k < 1000; ++k) s.record(k * kMs, k * kMs, 0);
  for (int64_t k = 3500; k < 5000; ++k) s.record(k * kMs, k * kMs, 0);
  const RateSummary r = s.summary(0, 5000 * kMs);
  EXPECT_EQ(r.full_windows, 5);
  EXPECT_DOUBLE_EQ(r.median_window_hz, 500.0);
  EXPECT_DOUBLE_EQ(r.worst_window_hz, 0.0);
  EXPECT_DOUBLE_EQ(r.worst_lateness_s, 0.0);
  EXPECT_EQ(r.verdict, RateVerdict::kNotKept);
  EXPECT_EQ(r.reason, "worst window 0.0 Hz < 99 % of nominal");
  // The windows after the last start that are over by the end count as empty ones: to 7000 ms,
  // two more (0, 0, 0, 0, 500, 1000, 1000 -> median 0).
  const RateSummary longer = s.summary(0, 7000 * kMs);
  EXPECT_EQ(longer.full_windows, 7);
  EXPECT_DOUBLE_EQ(longer.median_window_hz, 0.0);
}

TEST(RateStats, ExactlyTheThresholdKeepsTheRateAndTheMedianOfTwoIsTheirMean) {
  // 200 Hz: 198 executions in the first second (99 %), 200 in the second.
  RateStats s(5 * kMs);
  for (int64_t k = 0; k < 198; ++k) s.record(k * 5 * kMs, k * 5 * kMs, 0);
  for (int64_t k = 0; k < 200; ++k) s.record(1000 * kMs + k * 5 * kMs, 1000 * kMs + k * 5 * kMs, 0);
  const RateSummary r = s.summary(0, 2000 * kMs);
  EXPECT_EQ(r.full_windows, 2);
  EXPECT_DOUBLE_EQ(r.median_window_hz, 199.0);
  EXPECT_DOUBLE_EQ(r.worst_window_hz, 198.0);
  EXPECT_EQ(r.verdict, RateVerdict::kKept) << r.reason;
  EXPECT_EQ(r.reason, "");
}

TEST(RateStats, ALatenessOfOnePeriodFails) {
  RateStats s(5 * kMs);
  for (int64_t k = 0; k < 400; ++k) s.record(k * 5 * kMs, k * 5 * kMs + (k == 7 ? 5 * kMs : 0), 0);
  const RateSummary r = s.summary(0, 2000 * kMs);
  EXPECT_DOUBLE_EQ(r.worst_lateness_s, 0.005);
  // 399 of 400 at 0, one at 5 ms: the 396th smallest (p99) is a 0, in the bin [0, 50) us: its edge.
  EXPECT_NEAR(r.p99_lateness_s, 50e-6, 1e-12);
  EXPECT_EQ(r.verdict, RateVerdict::kNotKept);
  EXPECT_EQ(r.reason, "worst lateness 5.000 ms >= 5.000 ms");
  // With a looser criterion it is kept.
  EXPECT_EQ(s.summary(0, 2000 * kMs, RateCriteria{0.99, 1.5}).verdict, RateVerdict::kKept);
}

TEST(RateStats, BeyondTenPeriodsTheP99HasBinsOfOnePeriodAndBeyondAThousandItIsTheWorst) {
  // 1 kHz, 100 executions: 98 on time, the 99th smallest 25.5 ms late, the worst 500 ms. The p99
  // (the 99th smallest) is in the bin [25, 26) ms of whole periods above 10 ms: 26 ms.
  RateStats s(1 * kMs);
  for (int64_t k = 0; k < 100; ++k) {
    const int64_t lateness = k == 40 ? 25 * kMs + 500 * kUs : k == 70 ? 500 * kMs : 0;
    s.record(k * kMs, k * kMs + lateness, 0);
  }
  EXPECT_DOUBLE_EQ(s.summary(0, 0).p99_lateness_s, 0.026);
  EXPECT_DOUBLE_EQ(s.summary(0, 0).worst_lateness_s, 0.5);
  // All beyond 1000 periods (1 s): the p99 is the worst.
  RateStats t(1 * kMs);
  for (int64_t k = 0; k < 10; ++k) t.record(k * kMs, k * kMs + 2000 * kMs + k * kUs, 0);
  EXPECT_DOUBLE_EQ(t.summary(0, 0).p99_lateness_s, 2.000009);  // 2 s + 9 us
  EXPECT_DOUBLE_EQ(t.summary(0, 0).worst_lateness_s, 2.000009);
}

TEST(RateStats, NoExecutionAndShortRuns) {
  RateStats s(1 * kMs);
  const RateSummary never = s.summary(0, 2000 * kMs);
  EXPECT_EQ(never.executions, 0);
  EXPECT_EQ(never.verdict, RateVerdict::kNotKept);
  EXPECT_EQ(never.reason, "no execution in 2.0 s");
  EXPECT_EQ(s.summary(0, 500 * kMs).verdict, RateVerdict::kNoFullWindow);
  s.record(0, 0, 0);
  s.record(kMs, kMs, 0);
  const RateSummary short_run = s.summary(0, 900 * kMs);
  EXPECT_EQ(short_run.full_windows, 0);
  EXPECT_EQ(short_run.verdict, RateVerdict::kNoFullWindow);
  EXPECT_DOUBLE_EQ(short_run.mean_hz, 1000.0);
}

TEST(RateStats, SlowLoopsUseTenPeriodWindows) {
  RateStats s(500 * kMs);  // 2 Hz: windows of 5 s
  EXPECT_EQ(s.window_ns(), 5000 * kMs);
  for (int64_t k = 0; k < 20; ++k) s.record(k * 500 * kMs, k * 500 * kMs, 0);
  const RateSummary r = s.summary(0, 10000 * kMs);
  EXPECT_EQ(r.full_windows, 2);
  EXPECT_DOUBLE_EQ(r.median_window_hz, 2.0);
}

TEST(ClockLagStats, LagFromTheFirstAdvance) {
  ClockLagStats c;
  c.record(1 * kMs, 10'000 * kMs);
  c.record(2 * kMs, 10'001 * kMs);              // on time: lag 0
  c.record(3 * kMs, 10'003 * kMs + 500 * kUs);  // 3.5 ms of wall for 2 ms of clock: 1.5 ms behind
  c.record(4 * kMs, 10'003 * kMs + 600 * kUs);  // 0.6 ms behind
  const ClockLagSummary s = c.summary();
  EXPECT_EQ(s.ticks, 4);
  EXPECT_DOUBLE_EQ(s.worst_lag_s, 0.0015);
  EXPECT_DOUBLE_EQ(s.worst_lag_sim_time_s, 0.003);
  EXPECT_DOUBLE_EQ(s.final_lag_s, 0.0006);
  EXPECT_DOUBLE_EQ(s.p99_lag_s, 0.0015);  // the 4th smallest of 4; its bin's edge 1.51 ms is capped at the worst
  EXPECT_NEAR(s.real_time_factor, 3.0 / 3.6, 1e-12);
}

TEST(ClockLagStats, LagsBeyondOneSecondHaveBinsOfTenMilliseconds) {
  // 200 advances of 1 ms: the first 197 on time, then 2.5 s, 2.6 s and 3 s behind. p99 = the 198th
  // smallest, 2.5 s, in the bin [2.50, 2.51) s: 2.51 s.
  ClockLagStats c;
  for (int64_t k = 0; k < 200; ++k) {
    const int64_t lag = k == 197 ? 2500 * kMs : k == 198 ? 2600 * kMs : k == 199 ? 3000 * kMs : 0;
    c.record(k * kMs, k * kMs + lag);
  }
  EXPECT_DOUBLE_EQ(c.summary().p99_lag_s, 2.51);
  EXPECT_DOUBLE_EQ(c.summary().worst_lag_s, 3.0);
}

TEST(ClockLagStats, AClockAheadOfTheWallHasNoLag) {
  ClockLagStats c;
  c.record(0, 0);
  c.record(5 * kMs, 1 * kMs);
  EXPECT_DOUBLE_EQ(c.summary().worst_lag_s, 0.0);
  EXPECT_DOUBLE_EQ(c.summary().final_lag_s, -0.004);
}

TEST(SimClock, CrossingIsTheFirstAdvanceToOrPastATime) {
  SimClock clock;
  EXPECT_EQ(clock.crossing_wall_ns(0), -1);
  clock.set(1000, 50);
  clock.set(2000, 60);
  clock.set(2000, 65);  // no advance: the crossing of 2000 stays at 60
  clock.set(5000, 90);
  EXPECT_EQ(clock.crossing_wall_ns(0), 50);
  EXPECT_EQ(clock.crossing_wall_ns(1000), 50);
  EXPECT_EQ(clock.crossing_wall_ns(1500), 60);
  EXPECT_EQ(clock.crossing_wall_ns(2000), 60);
  EXPECT_EQ(clock.crossing_wall_ns(3000), 90);
  EXPECT_EQ(clock.crossing_wall_ns(5001), -1);
  EXPECT_FALSE(clock.set(10, 100));  // older: ignored
  EXPECT_EQ(clock.crossing_wall_ns(5000), 90);
}

TEST(SimClock, OnlyTheLastCrossingsAreKept) {
  SimClock clock;
  const int n = SimClock::kCrossings + 10;
  for (int i = 1; i <= n; ++i) clock.set(i * 10, i * 1000);
  // The oldest kept advance is number 11 (to 110 at 11000): older times get its wall time.
  EXPECT_EQ(clock.crossing_wall_ns(10), 11'000);
  EXPECT_EQ(clock.crossing_wall_ns(110), 11'000);
  EXPECT_EQ(clock.crossing_wall_ns(115), 12'000);
  EXPECT_EQ(clock.crossing_wall_ns(n * 10), n * 1000);
}

// ---- the executor's records --------------------------------------------------------------------

std::unique_ptr<Graph> make_graph(const std::string& text, bool realtime) {
  test::isolate_dds();
  RunOptions opts;
  opts.library_dirs = {test::lib_dir()};
  opts.realtime = realtime;
  return std::make_unique<Graph>(parse_graph(text, "g.yaml"), opts);
}

const LoopReport* find_loop(const RealtimeReport& r, const std::string& component, const std::string& loop) {
  for (const LoopReport& l : r.loops) {
    if (l.component == component && l.loop == loop) return &l;
  }
  return nullptr;
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return pred();
}

constexpr const char* kSimProbe = R"(
clock: sim
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 0.01, work_s: 0, required: false, rate_hz: 100}
)";

TEST(RealtimeReport, ASimTimerThatSkipsPeriodsCountsThem) {
  auto g = make_graph(kSimProbe, true);
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  SimClock* clock = g->sim_clock();
  // Step 10 ms at a time until the timer has fired twice: from then on it is due one period after
  // the clock's time.
  // Time 0 before the start, so that the executor's first look sees it (the timer is then due at
  // 10 ms; if it first saw 10 ms, at 20 ms, and the loop takes one more step).
  int64_t t = 0;
  clock->set(t);
  g->start();
  std::this_thread::sleep_for(100ms);
  while (probe->timer_calls.load() < 2 && t < 100 * kMs) {
    t += 10 * kMs;
    const int before = probe->timer_calls.load();
    clock->set(t);
    wait_for([&] { return probe->timer_calls.load() > before; }, 5s);
  }
  ASSERT_EQ(probe->timer_calls.load(), 2);
  // A jump of 5 periods: the call due at t + 10 ms runs at t + 50 ms and skips t + 20, 30, 40, 50.
  clock->set(t + 50 * kMs);
  ASSERT_TRUE(wait_for([&] { return probe->timer_calls.load() == 3; }, 5s));
  g->stop();
  const RealtimeReport r = g->realtime_report();
  ASSERT_TRUE(r.measured);
  EXPECT_TRUE(r.sim_clock);
  const LoopReport* timer = find_loop(r, "/probe", "timer 0");
  ASSERT_NE(timer, nullptr);
  EXPECT_FALSE(timer->declared);
  EXPECT_FALSE(timer->wall);
  EXPECT_EQ(timer->stats.executions, 3);
  EXPECT_EQ(timer->stats.missed_periods, 4);
  EXPECT_DOUBLE_EQ(timer->stats.nominal_hz, 100.0);
  // The declared loop, ticked by the timer with the clock's time: its due times t - 10, t, t + 50
  // ms leave 4 periods out.
  const LoopReport* declared = find_loop(r, "/probe", "probe");
  ASSERT_NE(declared, nullptr);
  EXPECT_TRUE(declared->declared);
  EXPECT_EQ(declared->stats.executions, 3);
  EXPECT_EQ(declared->stats.missed_periods, 4);
  EXPECT_GE(declared->stats.worst_lateness_s, 0.0);
  EXPECT_LT(declared->stats.worst_lateness_s, 60.0);
  // The clock was set by hand, not from /clock: no lag was measured, so it has no verdict.
  EXPECT_EQ(r.clock_lag.ticks, 0);
  EXPECT_EQ(r.clock_verdict, RateVerdict::kNoFullWindow);
  EXPECT_DOUBLE_EQ(r.max_clock_lag_s, 0.01);
}

TEST(RealtimeReport, SimTimeWithoutRealtimeIsNotMeasured) {
  auto g = make_graph(kSimProbe, false);
  g->start();
  g->sim_clock()->set(0);
  g->sim_clock()->set(100 * kMs);
  std::this_thread::sleep_for(20ms);
  g->stop();
  const RealtimeReport r = g->realtime_report();
  EXPECT_FALSE(r.measured);
  EXPECT_TRUE(r.loops.empty());
}

TEST(RealtimeReport, WallTimersAreMeasuredOnTheWallClock) {
  auto g = make_graph(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 0.002, work_s: 0, required: false, rate_hz: 500, wall_timer_period_s: 0.005}
)",
                      false);
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  g->start();
  ASSERT_TRUE(wait_for([&] { return probe->timer_calls.load() >= 20 && probe->wall_timer_calls.load() >= 5; }, 10s));
  g->stop();
  const RealtimeReport r = g->realtime_report();
  ASSERT_TRUE(r.measured);
  EXPECT_FALSE(r.sim_clock);
  ASSERT_EQ(r.loops.size(), 3u);  // in declaration order: the wall timer, the rate, the timer
  EXPECT_EQ(r.loops[0].loop, "timer 0");
  EXPECT_DOUBLE_EQ(r.loops[0].stats.nominal_hz, 200.0);
  EXPECT_EQ(r.loops[1].loop, "probe");
  EXPECT_EQ(r.loops[2].loop, "timer 1");
  for (const LoopReport& l : r.loops) EXPECT_TRUE(l.wall) << l.loop;
  EXPECT_EQ(r.loops[0].stats.executions, probe->wall_timer_calls.load());
  EXPECT_EQ(r.loops[1].stats.executions, probe->timer_calls.load());
  EXPECT_EQ(r.loops[2].stats.executions, probe->timer_calls.load());
  EXPECT_GT(r.measured_s, 0.0);
}

TEST(RealtimeReport, ALoopAnsweringAnInputIsDueWhenTheInputWasWritten) {
  // The probe ticks its loop "trigger" (100 Hz) with each sample's seq as the period index and the
  // sample's source timestamp as its due time. Samples 1, 2 and 5, written with source timestamps
  // 50 ms before the write: each is at least 50 ms late; 3 and 4 are missed periods.
  auto g = make_graph(R"(
components:
  - name: probe
    library: tabv_test_probe
    params: {timer_period_s: 1, work_s: 0, required: false, trigger_rate_hz: 100}
)",
                      false);
  auto* probe = static_cast<test::Probe*>(g->component("/probe"));
  const dds_entity_t pp = dds::create_participant(g->domain(), "/test_trigger_pub", dds::kUserDataTool);
  dds_qos_t* q = QosProfile::reliable().to_dds();
  const dds_entity_t wr =
      dds_create_writer(pp, dds_create_topic(pp, &tabv_msgs_Ping_desc, "rt/trigger", nullptr, nullptr), q, nullptr);
  dds_delete_qos(q);
  ASSERT_TRUE(wait_for(
      [&] {
        dds_publication_matched_status_t st{};
        dds_get_publication_matched_status(wr, &st);
        return st.current_count > 0;
      },
      5s));
  g->start();
  const auto delivered = [&] {
    std::lock_guard<std::mutex> lock(probe->mutex);
    return probe->trigger_pairs.size();
  };
  size_t n = 0;
  for (const uint64_t seq : {1u, 2u, 5u}) {
    tabv_msgs_Ping msg{};
    msg.seq = seq;
    ASSERT_EQ(dds_write_ts(wr, &msg, WallClock().now_ns() - 50 * kMs), DDS_RETCODE_OK);
    ++n;
    ASSERT_TRUE(wait_for([&] { return delivered() == n; }, 5s));
  }
  g->stop();
  dds_delete(pp);
  const RealtimeReport r = g->realtime_report();
  const LoopReport* trigger = find_loop(r, "/probe", "trigger");
  ASSERT_NE(trigger, nullptr);
  EXPECT_TRUE(trigger->declared);
  EXPECT_EQ(trigger->stats.executions, 3);
  EXPECT_EQ(trigger->stats.missed_periods, 2);
  EXPECT_GE(trigger->stats.worst_lateness_s, 0.050);
  EXPECT_GE(trigger->stats.p99_lateness_s, 0.050);
  EXPECT_LT(trigger->stats.worst_lateness_s, 5.050);
}

TEST(RealtimeReport, BadDeclaredRatesNameTheComponent) {
  try {
    make_graph("components:\n  - {name: probe, library: tabv_test_probe, params: {required: false, rate_hz: 2e6}}\n",
               false);
    FAIL() << "a rate above 1 MHz was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("component /probe: rate 'probe' must be in (0, 1e6] Hz"), std::string::npos)
        << e.what();
  }
  try {
    make_graph(
        "components:\n  - {name: probe, library: tabv_test_probe, params: {required: false, rate_hz: 10, "
        "declare_twice: true}}\n",
        false);
    FAIL() << "a rate declared twice was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("component /probe: rate 'probe' declared twice"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tabv
