#pragma once
#include <atomic>
#include <mutex>
#include <vector>

#include "tabv/runtime/component.hpp"

namespace tabv::test {
class Probe final : public Component {
 public:
  explicit Probe(Context& ctx);
  std::atomic<int> overlaps{0};
  std::mutex mutex;
  std::vector<uint64_t> received[2];
  std::vector<int64_t> timer_times_ns;  // written on the executor thread; read after stop
  std::atomic<int> wall_timer_calls{0};
  std::atomic<int> timer_calls{0};
  int64_t last_data_seq = -1;
  std::atomic<int> data_calls{0};
  std::vector<std::pair<int64_t, int64_t>> trigger_pairs;  // (trigger seq, newest data seq then)

 private:
  void enter();
  void leave();
  void on(const tabv_msgs_Ping& m, int port);
  Context& ctx_;
  std::atomic<int> inside_{0};
  int64_t work_ns_ = 0;
  Subscription data_;
  RateMonitor rate_;  // param rate_hz > 0: the loop "probe", ticked by the timer, due at the clock's now
  Subscription trigger_;
  RateMonitor trigger_rate_;  // param trigger_rate_hz > 0: the loop "trigger", one per "trigger" sample
  int64_t trigger_period_ns_ = 0;
};
}  // namespace tabv::test
