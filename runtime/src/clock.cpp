#include "tabv/runtime/clock.hpp"

#include <algorithm>
#include <chrono>

namespace tabv {

int64_t WallClock::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool SimClock::set(int64_t t_ns) {
  int64_t current = now_ns_.load(std::memory_order_acquire);
  if (started() && t_ns < current) return false;
  now_ns_.store(t_ns, std::memory_order_release);
  started_.store(true, std::memory_order_release);
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, fn] : observers_) fn();
  return true;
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
