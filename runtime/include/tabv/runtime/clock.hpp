#pragma once
/// The clock abstraction. Components read time only through their Clock, so a graph runs the same
/// against the wall clock or against simulated time published on the clock topic.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

namespace tabv {

enum class ClockType { kWall, kSim };

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time, ns. Wall: since the Unix epoch. Sim: since the start of the simulation.
  virtual int64_t now_ns() const = 0;
  virtual ClockType type() const = 0;
  double now_s() const { return static_cast<double>(now_ns()) * 1e-9; }
};

/// Real time (std::chrono::system_clock), like ROS time without use_sim_time.
class WallClock final : public Clock {
 public:
  int64_t now_ns() const override;
  ClockType type() const override { return ClockType::kWall; }
};

/// The steady clock (std::chrono::steady_clock), ns: the runtime's wall time for timers and rate
/// statistics.
int64_t steady_now_ns();

/// Simulated time: advanced by whoever owns simulation time (the clock topic, or a test). Time never
/// goes backwards: an older value is ignored. Observers are called after each advance (the
/// executors use this to wake and run due timers).
class SimClock final : public Clock {
 public:
  int64_t now_ns() const override { return now_ns_.load(std::memory_order_acquire); }
  ClockType type() const override { return ClockType::kSim; }
  /// Sets the time; returns false (and changes nothing) if `t_ns` is older than the current time.
  /// `wall_ns` is the steady-clock time of the advance (steady_now_ns(); a test may pass its own),
  /// kept for crossing_wall_ns.
  bool set(int64_t t_ns, int64_t wall_ns);
  bool set(int64_t t_ns) { return set(t_ns, steady_now_ns()); }
  /// The wall time (as given to set) of the first advance that took the clock to `t_ns` or beyond:
  /// when simulated time crossed `t_ns` in this process. -1 while the clock is still before it.
  /// Only the last kCrossings advances are kept: for an older time it returns the oldest kept,
  /// which is later than the true crossing. Thread-safe; never allocates.
  int64_t crossing_wall_ns(int64_t t_ns) const;
  static constexpr int kCrossings = 1024;
  /// True once a time has been set.
  bool started() const { return started_.load(std::memory_order_acquire); }
  using Observer = std::function<void()>;
  /// Adds an observer; returns an id for remove_observer.
  int add_observer(Observer fn);
  void remove_observer(int id);

 private:
  std::atomic<int64_t> now_ns_{0};
  std::atomic<bool> started_{false};
  std::mutex mutex_;
  std::vector<std::pair<int, Observer>> observers_;
  int next_id_ = 0;
  struct Crossing {
    int64_t t_ns;
    int64_t wall_ns;
  };
  mutable std::mutex crossings_mutex_;
  std::array<Crossing, kCrossings> crossings_{};  // a ring: the newest at newest_
  int newest_ = -1;
  int kept_ = 0;
};

}  // namespace tabv
