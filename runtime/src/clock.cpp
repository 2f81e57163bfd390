#include "tabv/runtime/clock.hpp"

#include <algorithm>
#include <chrono>

namespace tabv {

int64_t WallClock::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool SimClock::set(int64_t t_ns, int64_t wall_ns) {
  int64_t current = now_ns_.load(std::memory_order_acquire);
  if (started() && t_ns < current) return false;
  {
    // Before the time is published: whoever sees the new time finds its crossing.
    std::lock_guard<std::mutex> lock(crossings_mutex_);
    if (kept_ == 0 || t_ns > crossings_[static_cast<size_t>(newest_)].t_ns) {
      newest_ = (newest_ + 1) % kCrossings;
      crossings_[static_cast<size_t>(newest_)] = {t_ns, wall_ns};
      kept_ = std::min(kept_ + 1, kCrossings);
    }
  }
  now_ns_.store(t_ns, std::memory_order_release);
  started_.store(true, std::memory_order_release);
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, fn] : observers_) fn();
  return true;
}

int64_t SimClock::crossing_wall_ns(int64_t t_ns) const {
  std::lock_guard<std::mutex> lock(crossings_mutex_);
  if (kept_ == 0 || crossings_[static_cast<size_t>(newest_)].t_ns < t_ns) return -1;
  // Back from the newest advance while the one before it is still at or past t_ns.
  int64_t wall = crossings_[static_cast<size_t>(newest_)].wall_ns;
  for (int i = 1; i < kept_; ++i) {
    const Crossing& c = crossings_[static_cast<size_t>((newest_ - i + kCrossings) % kCrossings)];
    if (c.t_ns < t_ns) break;
    wall = c.wall_ns;
  }
  return wall;
}

int SimClock::add_observer(Observer fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  observers_.emplace_back(next_id_, std::move(fn));
  return next_id_++;
}

void SimClock::remove_observer(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  observers_.erase(std::remove_if(observers_.begin(), observers_.end(), [id](const auto& p) { return p.first == id; }),
                   observers_.end());
}

}  // namespace tabv
