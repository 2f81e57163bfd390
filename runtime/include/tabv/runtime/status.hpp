#pragma once
/// A component's status topic (port "~/status" -> "/<component>/status"): a level, a message and
/// named numbers (solver summaries, fallback states, collisions), for `tabv topic echo`.
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>

#include "tabv/runtime/component.hpp"
#include "tabv/runtime/message.hpp"

namespace tabv {

enum class StatusLevel { kDebug, kInfo, kWarn, kError };

class StatusPublisher {
 public:
  StatusPublisher() = default;
  /// Keeps the last 200 statuses for slow subscribers (a recorder on a loaded machine loses none
  /// unless it falls that far behind).
  explicit StatusPublisher(Context& ctx, const std::string& port = "~/status",
                           const QosProfile& qos = QosProfile{Reliability::kReliable, Durability::kVolatile, 200});

  /// Publishes one status. Reuses its sample; allocates only when a message or a value list grows.
  void publish(StatusLevel level, const std::string& message,
               std::initializer_list<std::pair<const char*, double>> values = {});

 private:
  Context* ctx_ = nullptr;
  Publisher<tabv_msgs_Status> pub_;
  std::shared_ptr<Message<tabv_msgs_Status>> msg_;
};

}  // namespace tabv
