// Test component that hangs, for the signal handling of `tabv run`: param `hang_in` is
// "constructor" (it never returns from its constructor) or "timer" (its first timer callback never
// returns, so stopping the graph hangs). It says where it is on stderr, directly (the runtime
// holds log lines while the graph loads).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "tabv/runtime/component.hpp"
#include "tabv/runtime/error.hpp"

namespace tabv::test {

[[noreturn]] void hang(const char* where) {
  std::fprintf(stderr, "hang: hanging in the %s\n", where);
  std::fflush(stderr);
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

class Hang final : public Component {
 public:
  explicit Hang(Context& ctx) {
    const std::string where = ctx.params().get("hang_in", std::string("timer"), {"", {}, {}, "constructor or timer"});
    if (where == "constructor") hang("constructor");
    if (where != "timer") throw Error("hang_in must be constructor or timer");
    ctx.add_wall_timer(0.01, [] { hang("timer"); });
  }
};

}  // namespace tabv::test

TABV_REGISTER_COMPONENT(tabv::test::Hang, "tabv::test::Hang")
