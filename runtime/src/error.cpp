#include "tabv/runtime/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace tabv {

dds_return_t dds_check(dds_return_t ret, const std::string& what) {
  if (ret < 0) {
    throw Error("DDS error while trying to " + what + ": " + dds_strretcode(ret));
  }
  return ret;
}

namespace detail {
void check_failed(const char* expr, const char* file, int line, const std::string& msg) {
  std::fprintf(stderr, "tabv: check failed at %s:%d: %s: %s\n", file, line, expr, msg.c_str());
  std::fflush(stderr);
  std::abort();
}
}  // namespace detail

}  // namespace tabv
