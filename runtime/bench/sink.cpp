#include <string>

#include "bench_components.hpp"

namespace tabv::bench {

Sink::Sink(Context& ctx) {
  const std::string mode = ctx.params().get("mode", "ping", {"", {}, {}, "ping or cloud"});
  const int64_t expected = ctx.params().get("count", int64_t{1000}, {"", 1.0, 1e9, "messages expected"});
  latencies_us.reserve(static_cast<size_t>(expected));
  if (mode == "ping") {
    ctx.subscribe<tabv_msgs_Ping>(
        "bench_ping", QosProfile{Reliability::kReliable, Durability::kVolatile, 100}, [this](const tabv_msgs_Ping& m) {
          const int64_t now = monotonic_ns();
          if (latencies_us.size() < latencies_us.capacity()) {
            latencies_us.push_back(static_cast<double>(now - m.header.stamp_ns) * 1e-3);
          }
          const auto seq = static_cast<int64_t>(m.seq);
          if (seq <= last_seq_) out_of_order.fetch_add(1);
          if (m.samples._length != 25 || m.samples._buffer[24] != static_cast<double>(seq + 24)) {
            corrupt.fetch_add(1);
          }
          last_seq_ = seq;
          received.fetch_add(1);
        });
  } else {
    ctx.subscribe<tabv_msgs_PointCloud>(
        "bench_cloud", QosProfile{Reliability::kReliable, Durability::kVolatile, 30},
        [this](const tabv_msgs_PointCloud& m) {
          const int64_t now = monotonic_ns();
          if (latencies_us.size() < latencies_us.capacity()) {
            latencies_us.push_back(static_cast<double>(now - m.header.stamp_ns) * 1e-3);
          }
          const auto seq = m.xyz._length > 0 ? static_cast<int64_t>(m.xyz._buffer[0]) : -1;
          if (seq <= last_seq_) out_of_order.fetch_add(1);
          if (m.xyz._length != m.width * 3 || m.xyz._buffer[m.xyz._length - 1] != static_cast<float>(seq)) {
            corrupt.fetch_add(1);
          }
          last_seq_ = seq;
          received.fetch_add(1);
        });
  }
}

}  // namespace tabv::bench

TABV_REGISTER_COMPONENT(tabv::bench::Sink, "tabv::bench::Sink")
