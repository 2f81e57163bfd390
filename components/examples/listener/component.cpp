// Example subscriber: logs each tabv_msgs_Ping it receives and checks its content against the
// talker's rule (position = (n, 2n, 3n), samples[k] = n + 0.5 k, text ending in " <n>").
//
// Ports
// | port | direction | IDL type         | QoS      |
// |------|-----------|------------------|----------|
// | ping | subscribe | tabv::msgs::Ping | reliable |
#include <cinttypes>
#include <cmath>
#include <string>

#include "tabv/runtime/component.hpp"

namespace tabv::examples {

struct ListenerParams {
  bool log_each = true;
  template <class V>
  void visit(V& v) {
    v("log_each", log_each, {"", {}, {}, "log every message (else only content errors)"});
  }
};

class Listener final : public Component {
 public:
  using Params = ListenerParams;  // what `tabv params` lists

  explicit Listener(Context& ctx) : ctx_(ctx), params_(ctx.params().load<ListenerParams>()) {
    ctx.subscribe<tabv_msgs_Ping>("ping", QosProfile::reliable(), [this](const tabv_msgs_Ping& msg) { on_ping(msg); });
  }

 private:
  void on_ping(const tabv_msgs_Ping& msg) {
    const double n = static_cast<double>(msg.seq);
    bool ok = msg.position.x == n && msg.position.y == 2.0 * n && msg.position.z == 3.0 * n;
    for (uint32_t k = 0; k < msg.samples._length; ++k) ok = ok && msg.samples._buffer[k] == n + 0.5 * k;
    const std::string text = msg.text != nullptr ? msg.text : "";
    const std::string suffix = " " + std::to_string(msg.seq);
    ok = ok && text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (!ok) {
      ctx_.log().error("content mismatch in message seq=%" PRIu64, msg.seq);
    } else if (params_.log_each) {
      ctx_.log().info("received seq=%" PRIu64 " text='%s' position=(%g, %g, %g) samples=%u ok", msg.seq, text.c_str(),
                      msg.position.x, msg.position.y, msg.position.z, msg.samples._length);
    }
  }

  Context& ctx_;
  ListenerParams params_;
};

}  // namespace tabv::examples

TABV_REGISTER_COMPONENT(tabv::examples::Listener, "tabv::examples::Listener")
