#pragma once
/// Rate statistics of periodic loops against the wall clock (`tabv run --realtime`'s report).
///
/// RateStats takes one record per execution of a loop: the wall time it was due, the wall time it
/// started and how many periods it skipped before it. From these it keeps, in storage allocated
/// once by its constructor (record() never allocates):
///   - the number of executions and of missed periods;
///   - lateness = start - due (an early start counts as 0): the worst exactly, the rest in a
///     histogram of 1 % of a period per bin up to 10 periods, then of one period per bin up to
///     1000 periods (p99 from it, see RateSummary);
///   - the achieved rate per window of wall time: windows of max(1 s, 10 periods) laid end to end
///     from the first execution; a window counts once it is over (complete) before the end of the
///     measurement, so the first and the last partial stretch never count and a stall shows as
///     windows with no execution. The worst window exactly; the rest in a histogram of 0.1 % of
///     the nominal rate per bin up to 4 times the nominal rate (the median from it).
/// ClockLagStats does the same for a simulated clock paced to the wall clock: how far it fell
/// behind. Both are plain arithmetic on the times they are given, so tests feed them fake times.
#include <cstdint>
#include <string>
#include <vector>

namespace tabv {

namespace detail {
/// Counts of durations: `fine_bins` bins of `fine_ns` from 0, then `coarse_bins` bins of
/// `coarse_ns`, then one bin for the rest; a negative duration counts as 0. Allocated once.
class DurationHistogram {
 public:
  DurationHistogram(int64_t fine_ns, int fine_bins, int64_t coarse_ns, int coarse_bins);
  void add(int64_t duration_ns);  ///< never allocates
  /// An upper bound of the p-quantile of the `n` durations added (nearest rank: the ceil(p n)-th
  /// smallest): the upper edge of its bin, at most `largest_ns` (the largest added), and
  /// `largest_ns` when it is in the last bin. 0 when `n` is 0.
  int64_t quantile_upper_ns(double p, int64_t n, int64_t largest_ns) const;

 private:
  int64_t fine_ns_;
  int fine_bins_;
  int64_t coarse_ns_;
  int coarse_bins_;
  std::vector<int64_t> counts_;  // fine_bins + coarse_bins + 1
};
}  // namespace detail

/// What "kept its rate" means. A loop keeps its rate when it has at least one complete window and
///   - every complete window achieved at least `min_window_rate_fraction` of the nominal rate,
///   - it missed no period,
///   - its worst lateness is below `max_lateness_periods` periods.
struct RateCriteria {
  double min_window_rate_fraction = 0.99;
  double max_lateness_periods = 1.0;
};

enum class RateVerdict {
  kKept,          ///< every criterion of RateCriteria holds
  kNotKept,       ///< one fails (RateSummary::reason says which)
  kNoFullWindow,  ///< measured for less than one window: no verdict
};
const char* to_string(RateVerdict verdict);

struct RateSummary {
  double nominal_hz = 0.0;
  double window_s = 0.0;          ///< length of a rate window
  int64_t executions = 0;         ///< callbacks (timers) or ticks (declared loops)
  int64_t missed_periods = 0;     ///< periods with no execution (skipped by a late timer, gaps in the due times)
  int64_t full_windows = 0;       ///< complete windows
  double mean_hz = 0.0;           ///< (executions - 1) / (last start - first start); 0 below two executions
  double median_window_hz = 0.0;  ///< median over the complete windows, to 0.1 % of the nominal rate (below)
  double worst_window_hz = 0.0;   ///< the complete window with the fewest executions (exact)
  /// p99 (nearest rank): an upper bound at most 1 % of a period above the true one up to 10
  /// periods, one period above up to 1000 periods, the worst beyond.
  double p99_lateness_s = 0.0;
  double worst_lateness_s = 0.0;  ///< exact
  RateVerdict verdict = RateVerdict::kNoFullWindow;
  std::string reason;  ///< kNotKept: every failed criterion, "; "-separated; else empty
};
// The median's resolution: a window's rate is binned down to a multiple of 0.1 % of the nominal
// rate, so it is exact when the nominal rate times the window is a divisor of 1000 executions
// (1 kHz and 200 Hz over 1 s windows) and at most 0.1 % low otherwise; a median above 4 times the
// nominal rate is reported as 4 times the nominal rate.

class RateStats {
 public:
  /// `period_ns` > 0: the nominal period. Allocates the histograms (about 48 KB).
  explicit RateStats(int64_t period_ns);

  /// One execution that was due at `due_ns` and started at `start_ns` (both wall time, one clock,
  /// ns), after skipping `missed_periods` periods. Starts are expected in order; one earlier than
  /// the previous counts in the previous one's window. Never allocates.
  void record(int64_t due_ns, int64_t start_ns, int64_t missed_periods);

  /// The figures and the verdict of a measurement from wall time `begin_ns` to `end_ns` (on the
  /// clock of record()), with the windows complete at `end_ns`. A loop that never ran although the
  /// measurement lasted a window did not keep its rate.
  RateSummary summary(int64_t begin_ns, int64_t end_ns, const RateCriteria& criteria = {}) const;

  int64_t period_ns() const { return period_ns_; }
  int64_t window_ns() const { return window_ns_; }

 private:
  static constexpr int kWindowRateBins = 4000;  // 0.1 % of the nominal rate each: up to 4 times it
  void close_window(int64_t count, int64_t windows);
  void close_windows_until(int64_t end_ns);

  int64_t period_ns_;
  int64_t window_ns_;
  int64_t executions_ = 0;
  int64_t missed_ = 0;
  int64_t worst_lateness_ns_ = 0;
  int64_t first_start_ns_ = 0;
  int64_t last_start_ns_ = 0;
  int64_t window_index_ = 0;  // of the window being filled, from the first start
  int64_t window_count_ = 0;  // executions in it so far
  int64_t full_windows_ = 0;
  int64_t worst_window_count_ = 0;
  detail::DurationHistogram lateness_hist_;
  std::vector<int64_t> window_rate_hist_;  // kWindowRateBins + 1 (the last: 4 times the nominal rate or more)
};

struct ClockLagSummary {
  int64_t ticks = 0;         ///< clock advances seen
  double worst_lag_s = 0.0;  ///< how far the clock was behind the wall clock at worst (exact; 0 if never behind)
  double worst_lag_sim_time_s = 0.0;  ///< the clock's time then
  double p99_lag_s = 0.0;    ///< an upper bound: 10 us above the true p99 up to 1 s, 10 ms up to 100 s, else the worst
  double final_lag_s = 0.0;  ///< at the last advance (< 0: ahead)
  double real_time_factor = 0.0;  ///< clock time per wall time between the first and the last advance
};

/// How far a simulated clock paced to the wall clock fell behind it. The lag of an advance to
/// clock time t seen at wall time w is (w - w0) - (t - t0), where (t0, w0) is the first advance
/// seen: the first advance defines where the clock should be at each wall time. A clock that never
/// waits for anything keeps the lag near 0; one that stops while the wall clock goes on builds it up.
class ClockLagStats {
 public:
  ClockLagStats();  ///< allocates the histogram (about 880 KB)
  /// An advance of the clock to `clock_ns`, seen at wall time `wall_ns`. Never allocates.
  void record(int64_t clock_ns, int64_t wall_ns);
  ClockLagSummary summary() const;

 private:
  int64_t ticks_ = 0;
  int64_t first_clock_ns_ = 0;
  int64_t first_wall_ns_ = 0;
  int64_t last_clock_ns_ = 0;
  int64_t last_wall_ns_ = 0;
  int64_t last_lag_ns_ = 0;
  int64_t worst_lag_ns_ = 0;
  int64_t worst_lag_clock_ns_ = 0;
  detail::DurationHistogram lag_hist_;  // 10 us bins up to 1 s, 10 ms bins up to 100 s
};

}  // namespace tabv
