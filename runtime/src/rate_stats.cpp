#include "tabv/runtime/rate_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tabv/runtime/error.hpp"

namespace tabv {

const char* to_string(RateVerdict verdict) {
  switch (verdict) {
    case RateVerdict::kKept:
      return "kept its rate";
    case RateVerdict::kNotKept:
      return "did NOT keep its rate";
    case RateVerdict::kNoFullWindow:
      return "no verdict (measured for less than one window)";
  }
  return "?";
}

namespace {
// The bin of the sample of 0-based rank `rank` in `hist`.
int64_t bin_at_rank(const std::vector<int64_t>& hist, int64_t rank) {
  int64_t seen = 0;
  for (size_t i = 0; i < hist.size(); ++i) {
    seen += hist[i];
    if (seen > rank) return static_cast<int64_t>(i);
  }
  return static_cast<int64_t>(hist.size()) - 1;
}

std::string format(const char* fmt, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof text, fmt, a, b);
  return text;
}
}  // namespace

namespace detail {

DurationHistogram::DurationHistogram(int64_t fine_ns, int fine_bins, int64_t coarse_ns, int coarse_bins)
    : fine_ns_(fine_ns),
      fine_bins_(fine_bins),
      coarse_ns_(coarse_ns),
      coarse_bins_(coarse_bins),
      counts_(static_cast<size_t>(fine_bins + coarse_bins + 1), 0) {
  TABV_CHECK(fine_ns > 0 && coarse_ns > 0 && fine_bins > 0 && coarse_bins >= 0, "bad histogram bins");
}

void DurationHistogram::add(int64_t duration_ns) {
  const int64_t d = std::max<int64_t>(0, duration_ns);
  const int64_t fine_end = fine_ns_ * fine_bins_;
  int64_t bin = fine_bins_ + coarse_bins_;  // the rest
  if (d < fine_end) {
    bin = d / fine_ns_;
  } else if ((d - fine_end) / coarse_ns_ < coarse_bins_) {
    bin = fine_bins_ + (d - fine_end) / coarse_ns_;
  }
  ++counts_[static_cast<size_t>(bin)];
}

int64_t DurationHistogram::quantile_upper_ns(double p, int64_t n, int64_t largest_ns) const {
  if (n <= 0) return 0;
  // 0-based rank of the ceil(p n)-th smallest.
  const auto rank =
      std::clamp<int64_t>(static_cast<int64_t>(std::ceil(p * static_cast<double>(n) - 1e-9)) - 1, 0, n - 1);
  const int64_t bin = bin_at_rank(counts_, rank);
  if (bin >= fine_bins_ + coarse_bins_) return largest_ns;
  const int64_t upper =
      bin < fine_bins_ ? (bin + 1) * fine_ns_ : fine_ns_ * fine_bins_ + (bin - fine_bins_ + 1) * coarse_ns_;
  return std::min(upper, largest_ns);
}

}  // namespace detail

RateStats::RateStats(int64_t period_ns)
    : period_ns_(period_ns),
      window_ns_(std::max<int64_t>(1'000'000'000, 10 * period_ns)),
      // 1 % of a period up to 10 periods, then one period up to 1000 periods.
      lateness_hist_(std::max<int64_t>(1, period_ns / 100), 1000, std::max<int64_t>(1, period_ns), 990),
      window_rate_hist_(kWindowRateBins + 1, 0) {
  TABV_CHECK(period_ns > 0, "a rate's period must be positive");
}

void RateStats::record(int64_t due_ns, int64_t start_ns, int64_t missed_periods) {
  const int64_t lateness = std::max<int64_t>(0, start_ns - due_ns);
  worst_lateness_ns_ = std::max(worst_lateness_ns_, lateness);
  lateness_hist_.add(lateness);
  missed_ += std::max<int64_t>(0, missed_periods);
  if (executions_ == 0) {
    first_start_ns_ = start_ns;
    last_start_ns_ = start_ns;
  }
  ++executions_;
  last_start_ns_ = std::max(last_start_ns_, start_ns);
  const int64_t index = std::max(window_index_, (start_ns - first_start_ns_) / window_ns_);
  if (index > window_index_) {
    close_window(window_count_, 1);              // the window being filled
    close_window(0, index - window_index_ - 1);  // and those with no execution since
    window_index_ = index;
    window_count_ = 0;
  }
  ++window_count_;
}

// Adds `windows` complete windows of `count` executions each.
void RateStats::close_window(int64_t count, int64_t windows) {
  if (windows <= 0) return;
  worst_window_count_ = full_windows_ == 0 ? count : std::min(worst_window_count_, count);
  full_windows_ += windows;
  // The rate in units of 0.1 % of the nominal rate: count / window over 1 / period, times 1000,
  // in integers (exact); count * period_ns stays far below 2^63 for any window a run has.
  const int64_t limit = static_cast<int64_t>(kWindowRateBins) * window_ns_ / 1000;  // 4 times nominal
  const int64_t bin = count * period_ns_ >= limit ? kWindowRateBins : count * period_ns_ * 1000 / window_ns_;
  window_rate_hist_[static_cast<size_t>(bin)] += windows;
}

void RateStats::close_windows_until(int64_t end_ns) {
  if (executions_ == 0) return;
  const int64_t complete = (end_ns - first_start_ns_) / window_ns_;  // windows over by end_ns
  if (complete <= window_index_) return;                             // the one being filled is not
  close_window(window_count_, 1);
  close_window(0, complete - window_index_ - 1);
  window_index_ = complete;
  window_count_ = 0;
}

RateSummary RateStats::summary(int64_t begin_ns, int64_t end_ns, const RateCriteria& criteria) const {
  RateStats s = *this;  // closing the windows up to end_ns changes the copy only
  s.close_windows_until(end_ns);
  RateSummary r;
  r.nominal_hz = 1e9 / static_cast<double>(period_ns_);
  r.window_s = static_cast<double>(window_ns_) * 1e-9;
  r.executions = s.executions_;
  r.missed_periods = s.missed_;
  r.full_windows = s.full_windows_;
  if (s.executions_ >= 2 && s.last_start_ns_ > s.first_start_ns_) {
    r.mean_hz =
        static_cast<double>(s.executions_ - 1) / (static_cast<double>(s.last_start_ns_ - s.first_start_ns_) * 1e-9);
  }
  if (s.full_windows_ > 0) {
    // The median: the mean of the two middle windows (one when their number is odd).
    const int64_t lo = bin_at_rank(s.window_rate_hist_, (s.full_windows_ - 1) / 2);
    const int64_t hi = bin_at_rank(s.window_rate_hist_, s.full_windows_ / 2);
    r.median_window_hz = 0.5 * static_cast<double>(lo + hi) * 1e-3 * r.nominal_hz;
    r.worst_window_hz = static_cast<double>(s.worst_window_count_) / r.window_s;
  }
  r.worst_lateness_s = static_cast<double>(s.worst_lateness_ns_) * 1e-9;
  r.p99_lateness_s =
      static_cast<double>(s.lateness_hist_.quantile_upper_ns(0.99, s.executions_, s.worst_lateness_ns_)) * 1e-9;
  if (s.executions_ == 0 && end_ns - begin_ns >= window_ns_) {
    r.verdict = RateVerdict::kNotKept;
    char text[80];
    std::snprintf(text, sizeof text, "no execution in %.1f s", static_cast<double>(end_ns - begin_ns) * 1e-9);
    r.reason = text;
    return r;
  }
  if (s.full_windows_ == 0) {
    r.verdict = RateVerdict::kNoFullWindow;
    return r;
  }
  std::string why;
  auto fail = [&why](const std::string& text) { why += (why.empty() ? "" : "; ") + text; };
  if (r.worst_window_hz < criteria.min_window_rate_fraction * r.nominal_hz) {
    fail(format("worst window %.1f Hz < %.3g %% of nominal", r.worst_window_hz,
                100.0 * criteria.min_window_rate_fraction));
  }
  if (r.missed_periods > 0) fail(std::to_string(r.missed_periods) + " missed period(s)");
  const double max_lateness_s = criteria.max_lateness_periods * static_cast<double>(period_ns_) * 1e-9;
  if (!(r.worst_lateness_s < max_lateness_s)) {
    fail(format("worst lateness %.3f ms >= %.3f ms", r.worst_lateness_s * 1e3, max_lateness_s * 1e3));
  }
  r.verdict = why.empty() ? RateVerdict::kKept : RateVerdict::kNotKept;
  r.reason = why;
  return r;
}

ClockLagStats::ClockLagStats() : lag_hist_(10'000, 100'000, 10'000'000, 9'900) {}

void ClockLagStats::record(int64_t clock_ns, int64_t wall_ns) {
  if (ticks_ == 0) {
    first_clock_ns_ = clock_ns;
    first_wall_ns_ = wall_ns;
  }
  ++ticks_;
  last_clock_ns_ = clock_ns;
  last_wall_ns_ = wall_ns;
  const int64_t lag = (wall_ns - first_wall_ns_) - (clock_ns - first_clock_ns_);
  last_lag_ns_ = lag;
  if (lag > worst_lag_ns_) {
    worst_lag_ns_ = lag;
    worst_lag_clock_ns_ = clock_ns;
  }
  lag_hist_.add(lag);
}

ClockLagSummary ClockLagStats::summary() const {
  ClockLagSummary r;
  r.ticks = ticks_;
  if (ticks_ == 0) return r;
  r.worst_lag_s = static_cast<double>(worst_lag_ns_) * 1e-9;
  r.worst_lag_sim_time_s = static_cast<double>(worst_lag_clock_ns_) * 1e-9;
  r.final_lag_s = static_cast<double>(last_lag_ns_) * 1e-9;
  r.p99_lag_s = static_cast<double>(lag_hist_.quantile_upper_ns(0.99, ticks_, worst_lag_ns_)) * 1e-9;
  if (last_wall_ns_ > first_wall_ns_) {
    r.real_time_factor =
        static_cast<double>(last_clock_ns_ - first_clock_ns_) / static_cast<double>(last_wall_ns_ - first_wall_ns_);
  }
  return r;
}

}  // namespace tabv
