#include "tabv/introspect/rate_stats.hpp"

#include <algorithm>
#include <cmath>

#include "tabv/runtime/error.hpp"

namespace tabv::introspect {

RateStats::RateStats(std::size_t window_intervals) {
  if (window_intervals == 0) throw Error("RateStats: window_intervals must be at least 1");
  intervals_.assign(window_intervals, 0.0);
}

void RateStats::add(double time_s) {
  if (messages_ > 0) {
    intervals_[next_] = time_s - last_time_s_;
    next_ = (next_ + 1) % intervals_.size();
    filled_ = std::min(filled_ + 1, intervals_.size());
  }
  last_time_s_ = time_s;
  ++messages_;
}

std::optional<RateReport> RateStats::report() const {
  if (filled_ == 0) return std::nullopt;
  double sum = 0.0;
  double lo = intervals_[0];
  double hi = intervals_[0];
  for (std::size_t i = 0; i < filled_; ++i) {
    sum += intervals_[i];
    lo = std::min(lo, intervals_[i]);
    hi = std::max(hi, intervals_[i]);
  }
  const double n = static_cast<double>(filled_);
  const double mean = sum / n;
  double var = 0.0;
  for (std::size_t i = 0; i < filled_; ++i) var += (intervals_[i] - mean) * (intervals_[i] - mean);
  RateReport r;
  r.average_rate_hz = mean > 0.0 ? 1.0 / mean : 0.0;
  r.min_interval_s = lo;
  r.max_interval_s = hi;
  r.std_dev_s = std::sqrt(var / n);
  r.window = filled_ + 1;
  return r;
}

}  // namespace tabv::introspect
