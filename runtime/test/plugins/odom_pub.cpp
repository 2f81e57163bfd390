// Test component: publishes tabv_msgs_Odometry on port "ping" (to clash with the talker's Ping).
#include "tabv/runtime/component.hpp"

namespace tabv::test {
class OdomPub final : public Component {
 public:
  explicit OdomPub(Context& ctx) : pub_(ctx.advertise<tabv_msgs_Odometry>("ping")) {}

 private:
  Publisher<tabv_msgs_Odometry> pub_;
};
}  // namespace tabv::test

TABV_REGISTER_COMPONENT(tabv::test::OdomPub, "tabv::test::OdomPub")
