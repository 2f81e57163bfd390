#pragma once
/// Errors of the runtime, in the three tiers of STYLE.md:
///  1. configure/load time: throw tabv::Error with a full message (caught at the top of `tabv`);
///  2. hot path: return a status enum plus message (per component);
///  3. invariants: TABV_CHECK, always on.
#include <dds/dds.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "tabv/config/error.hpp"  // tabv::Error, shared with the config loader and the model library

namespace tabv {

/// Turns a negative DDS return code into tabv::Error. The one place DDS codes become errors.
/// `what` says what was being done ("create reader for '/odom'").
dds_return_t dds_check(dds_return_t ret, const std::string& what);

namespace detail {
[[noreturn]] void check_failed(const char* expr, const char* file, int line, const std::string& msg);
}  // namespace detail

}  // namespace tabv

/// Always-on invariant check: TABV_CHECK(n > 0, "n = " << n).
#define TABV_CHECK(cond, msg)                                                        \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::ostringstream tabv_check_os_;                                             \
      tabv_check_os_ << msg;                                                         \
      ::tabv::detail::check_failed(#cond, __FILE__, __LINE__, tabv_check_os_.str()); \
    }                                                                                \
  } while (false)
