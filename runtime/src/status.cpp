#include "tabv/runtime/status.hpp"

#include <cstring>

namespace tabv {

StatusPublisher::StatusPublisher(Context& ctx, const std::string& port, const QosProfile& qos)
    : ctx_(&ctx),
      pub_(ctx.advertise<tabv_msgs_Status>(port, qos)),
      msg_(std::make_shared<Message<tabv_msgs_Status>>()) {
  set_string((*msg_)->component, ctx.name());
  set_string((*msg_)->header.frame_id, "");
}

void StatusPublisher::publish(StatusLevel level, const std::string& message,
                              std::initializer_list<std::pair<const char*, double>> values) {
  if (ctx_ == nullptr) return;
  tabv_msgs_Status& m = msg_->get();
  m.header.stamp_ns = ctx_->clock().now_ns();
  m.level = static_cast<tabv_msgs_StatusLevel>(static_cast<int>(level));
  if (m.message == nullptr || message != m.message) set_string(m.message, message);
  const auto n = static_cast<uint32_t>(values.size());
  // Names are kept allocated for the elements in use; elements past the length hold none (so
  // nothing leaks whether the sample is freed up to its length or its capacity).
  for (uint32_t i = n; i < m.values._length; ++i) {
    dds_string_free(m.values._buffer[i].name);
    m.values._buffer[i].name = nullptr;
  }
  if (n > m.values._length) resize_sequence(m.values, n);  // new elements are zeroed (name = null)
  m.values._length = n;
  uint32_t i = 0;
  for (const auto& [name, value] : values) {
    auto& nv = m.values._buffer[i++];
    if (nv.name == nullptr || std::strcmp(nv.name, name) != 0) set_string(nv.name, name);
    nv.value = value;
  }
  pub_.publish(m);
}

}  // namespace tabv
