// Example publisher: sends tabv_msgs_Ping at a configurable rate. A Ping has a nested struct
// (header, position) and a sequence (samples), so the example shows how to fill both.
//
// Ports
// | port | direction | IDL type        | rate      | QoS      |
// |------|-----------|-----------------|-----------|----------|
// | ping | publish   | tabv::msgs::Ping | `rate_hz` | reliable |
//
// Message content for sequence number n (the listener checks it):
//   position = (n, 2n, 3n) m, samples[k] = n + 0.5 k (k < `samples`), text = "<text> <n>".
#include <string>

#include "tabv/runtime/component.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv::examples {

struct TalkerParams {
  double rate_hz = 10.0;
  std::string text = "hello";
  int samples = 4;
  std::string frame_id = "world";
  template <class V>
  void visit(V& v) {
    v("rate_hz", rate_hz, {"Hz", 0.01, 10000.0, "publish rate"});
    v("text", text, {"", {}, {}, "text sent with each message"});
    v("samples", samples, {"", 0.0, 1e6, "length of the samples sequence"});
    v("frame_id", frame_id, {"", {}, {}, "header frame id"});
  }
};

class Talker final : public Component {
 public:
  using Params = TalkerParams;  // what `tabv params` lists

  explicit Talker(Context& ctx)
      : ctx_(ctx),
        params_(ctx.params().load<TalkerParams>()),
        pub_(ctx.advertise<tabv_msgs_Ping>("ping", QosProfile::reliable())) {
    set_string(msg_->header.frame_id, params_.frame_id);
    resize_sequence(msg_->samples, static_cast<uint32_t>(params_.samples));  // allocated once
    ctx.add_timer(1.0 / params_.rate_hz, [this] { tick(); });
    ctx.log().info("publishing on '%s' at %.1f Hz", pub_.topic().c_str(), params_.rate_hz);
  }

 private:
  void tick() {
    const double n = static_cast<double>(seq_);
    msg_->header.stamp_ns = ctx_.clock().now_ns();
    msg_->seq = seq_;
    msg_->position = {n, 2.0 * n, 3.0 * n};
    for (uint32_t k = 0; k < msg_->samples._length; ++k) msg_->samples._buffer[k] = n + 0.5 * k;
    set_string(msg_->text, params_.text + " " + std::to_string(seq_));
    std::string error;
    if (!pub_.publish(*msg_, &error)) ctx_.log().warn("publish failed: %s", error.c_str());
    ++seq_;
  }

  Context& ctx_;
  TalkerParams params_;
  Publisher<tabv_msgs_Ping> pub_;
  Message<tabv_msgs_Ping> msg_;
  uint64_t seq_ = 0;
};

}  // namespace tabv::examples

TABV_REGISTER_COMPONENT(tabv::examples::Talker, "tabv::examples::Talker")
