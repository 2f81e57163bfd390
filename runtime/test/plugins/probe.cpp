// Test component: subscribes to "in" (Ping) on two ports and has a fast timer (optionally declared
// rates: "probe", ticked by the timer, and "trigger", by each "trigger" sample); records, per callback,
// whether another callback of the same component was running (it must never be), and the order of
// the sequence numbers it received. Tests reach it through Graph::component().
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "probe.hpp"

namespace tabv::test {

Probe::Probe(Context& ctx) : ctx_(ctx) {
  const double timer_period_s = ctx.params().get("timer_period_s", 0.001, {"s", 1e-6, 10.0, ""});
  const double work_s = ctx.params().get("work_s", 0.0002, {"s", 0.0, 1.0, "time spent in each callback"});
  const bool required = ctx.params().get("required", true, {"", {}, {}, "inputs are required"});
  work_ns_ = static_cast<int64_t>(work_s * 1e9);
  SubscribeOptions opts;
  opts.required = required;
  SubscribeOptions optional;
  optional.required = false;
  const bool use_poll = ctx.params().get("poll", true, {"", {}, {}, "poll data before using it"});
  const double trigger_rate_hz =
      ctx.params().get("trigger_rate_hz", 0.0, {"Hz", 0.0, 1e6, "declared rate 'trigger'; 0: none"});
  if (trigger_rate_hz > 0.0) trigger_rate_ = ctx.declare_rate("trigger", trigger_rate_hz);
  trigger_period_ns_ = trigger_rate_hz > 0.0 ? static_cast<int64_t>(1e9 / trigger_rate_hz) : 0;
  trigger_ = ctx.subscribe<tabv_msgs_Ping>(
      "trigger", QosProfile::reliable(),
      [this, use_poll](const tabv_msgs_Ping& m) {
        // Sample k is for time k periods, due when it was written.
        trigger_rate_.tick(static_cast<int64_t>(m.seq) * trigger_period_ns_, trigger_.source_time_ns());
        if (use_poll) data_.poll();
        std::lock_guard<std::mutex> lock(mutex);
        trigger_pairs.emplace_back(static_cast<int64_t>(m.seq), last_data_seq);
      },
      optional);
  ctx.subscribe<tabv_msgs_Ping>(
      "in", QosProfile::reliable(), [this](const tabv_msgs_Ping& m) { on(m, 0); }, opts);
  ctx.subscribe<tabv_msgs_Ping>(
      "in2", QosProfile::reliable(), [this](const tabv_msgs_Ping& m) { on(m, 1); }, opts);
  const double wall_period_s = ctx.params().get("wall_timer_period_s", 0.0, {"s", 0.0, 10.0, "0: none"});
  if (wall_period_s > 0.0) ctx.add_wall_timer(wall_period_s, [this] { wall_timer_calls.fetch_add(1); });
  // "trigger" (subscribed before "data", so without poll() it would be handled first) records the
  // newest data sequence number seen after polling "data".
  SubscribeOptions data_options = optional;
  data_options.wake = ctx.params().get("data_wakes", true, {"", {}, {}, "a data sample wakes the executor"});
  if (ctx.params().get("data_even_only", false, {"", {}, {}, "filter: only even data sequence numbers"})) {
    data_options.filter = [](const void* sample, void*) {
      return static_cast<const tabv_msgs_Ping*>(sample)->seq % 2 == 0;
    };
  }
  data_ = ctx.subscribe<tabv_msgs_Ping>(
      "data", QosProfile::reliable(),
      [this](const tabv_msgs_Ping& m) {
        last_data_seq = static_cast<int64_t>(m.seq);
        data_calls.fetch_add(1);
      },
      data_options);
  const double rate_hz = ctx.params().get("rate_hz", 0.0, {"Hz", 0.0, 1e7, "declared rate of the timer; 0: none"});
  if (rate_hz > 0.0) rate_ = ctx.declare_rate("probe", rate_hz);
  if (ctx.params().get("declare_twice", false, {"", {}, {}, "declare the rate 'probe' a second time"})) {
    ctx.declare_rate("probe", rate_hz);
  }
  ctx.add_timer(timer_period_s, [this] {
    rate_.tick(ctx_.clock().now_ns());
    enter();
    timer_times_ns.push_back(ctx_.clock().now_ns());
    leave();
    timer_calls.fetch_add(1);
  });
}

void Probe::enter() {
  if (inside_.fetch_add(1) != 0) overlaps.fetch_add(1);
  const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(work_ns_);
  while (std::chrono::steady_clock::now() < until) {
  }
}
void Probe::leave() { inside_.fetch_sub(1); }

void Probe::on(const tabv_msgs_Ping& m, int port) {
  enter();
  {
    std::lock_guard<std::mutex> lock(mutex);
    received[port].push_back(m.seq);
  }
  leave();
}

}  // namespace tabv::test

TABV_REGISTER_COMPONENT(tabv::test::Probe, "tabv::test::Probe")
