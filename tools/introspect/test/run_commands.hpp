#pragma once
// Runs the introspection commands in-process as `tabv` would (CLI11, register_commands), with the
// output and errors captured: what the command tests compare with the exact text.
#include <sstream>
#include <string>
#include <vector>

#include "tabv/introspect/commands.hpp"

namespace tabv::introspect {

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs `tabv <args...>` in-process.
inline Result run(const std::vector<std::string>& args) {
  CLI::App app("tabv");
  Result r;
  int exit_code = -1;
  std::ostringstream out;
  std::ostringstream err;
  register_commands(app, &exit_code, out, err);
  r.code = parse_and_run(app, args, &exit_code, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace tabv::introspect
