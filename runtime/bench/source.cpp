// Benchmark source: `mode` ping publishes tabv_msgs_Ping with a 200-byte payload (25 doubles); cloud
// publishes a tabv_msgs_PointCloud of `points` points. header.stamp_ns is CLOCK_MONOTONIC at publish
// time; Ping.seq (cloud: xyz[0]) counts from 0. Stops after `count` messages.
#include <string>
#include <vector>

#include "bench_components.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::bench {

class Source final : public Component {
 public:
  explicit Source(Context& ctx)
      : ctx_(ctx),
        mode_(ctx.params().get("mode", "ping", {"", {}, {}, "ping or cloud"})),
        count_(ctx.params().get("count", int64_t{1000}, {"", 1.0, 1e9, "messages to send"})),
        wait_subscribers_(ctx.params().get("wait_subscribers", 1, {"", 0.0, 100.0, "matched readers to wait for"})) {
    const double rate_hz = ctx.params().get("rate_hz", 1000.0, {"Hz", 0.1, 100000.0, ""});
    const int points = ctx.params().get("points", 19200, {"", 1.0, 1e7, "points per cloud"});
    if (mode_ == "ping") {
      ping_pub_ =
          ctx.advertise<tabv_msgs_Ping>("bench_ping", QosProfile{Reliability::kReliable, Durability::kVolatile, 100});
      resize_sequence(ping_->samples, 25);
      set_string(ping_->header.frame_id, "bench");
    } else if (mode_ == "cloud") {
      cloud_pub_ = ctx.advertise<tabv_msgs_PointCloud>("bench_cloud",
                                                       QosProfile{Reliability::kReliable, Durability::kVolatile, 30});
      xyz_.assign(static_cast<size_t>(points) * 3, 0.5f);
      borrow_sequence(cloud_->xyz, xyz_.data(), xyz_.size());
      cloud_->width = static_cast<uint32_t>(points);
      cloud_->height = 1;
      set_string(cloud_->header.frame_id, "camera");
    } else {
      throw Error("param 'mode' must be ping or cloud, got '" + mode_ + "'");
    }
    ctx.add_timer(1.0 / rate_hz, [this] { tick(); });
  }

 private:
  void tick() {
    if (sent_ >= count_) return;
    const int matched = mode_ == "ping" ? ping_pub_.matched() : cloud_pub_.matched();
    if (matched < wait_subscribers_) return;  // writes before matching would be lost (volatile)
    if (mode_ == "ping") {
      ping_->seq = static_cast<uint64_t>(sent_);
      for (uint32_t k = 0; k < 25; ++k) ping_->samples._buffer[k] = static_cast<double>(sent_ + k);
      ping_->header.stamp_ns = monotonic_ns();
      ping_pub_.publish(*ping_);
    } else {
      xyz_[0] = static_cast<float>(sent_);
      xyz_.back() = static_cast<float>(sent_);
      cloud_->header.stamp_ns = monotonic_ns();
      cloud_pub_.publish(*cloud_);
    }
    ++sent_;
    if (sent_ == count_) ctx_.log().info("sent %lld messages", static_cast<long long>(sent_));
  }

  Context& ctx_;
  std::string mode_;
  int64_t count_;
  int wait_subscribers_;
  int64_t sent_ = 0;
  Publisher<tabv_msgs_Ping> ping_pub_;
  Publisher<tabv_msgs_PointCloud> cloud_pub_;
  Message<tabv_msgs_Ping> ping_;
  Message<tabv_msgs_PointCloud> cloud_;
  std::vector<float> xyz_;
};

}  // namespace tabv::bench

TABV_REGISTER_COMPONENT(tabv::bench::Source, "tabv::bench::Source")
