#pragma once
// Components of the runtime benchmark: a source publishing at a fixed rate and a sink measuring
// publish-to-callback latency (both stamp with CLOCK_MONOTONIC, which is shared by all processes of
// one machine) and counting what arrives.
#include <time.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "tabv/runtime/component.hpp"

namespace tabv::bench {

inline int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class Sink final : public Component {
 public:
  explicit Sink(Context& ctx);
  std::vector<double> latencies_us;  // preallocated; only the executor thread writes
  std::atomic<int64_t> received{0};
  std::atomic<int64_t> out_of_order{0};
  std::atomic<int64_t> corrupt{0};

 private:
  int64_t last_seq_ = -1;
};

}  // namespace tabv::bench
