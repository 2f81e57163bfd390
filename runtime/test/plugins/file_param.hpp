#pragma once
// Test component: resolves its param `file` with Context::resolve_path; tests read the result
// through Graph::component().
#include <string>

#include "tabv/runtime/component.hpp"

namespace tabv::test {
class FileParam final : public Component {
 public:
  explicit FileParam(Context& ctx)
      : resolved(ctx.resolve_path(ctx.params().get("file", std::string(), {"", {}, {}, "a file"}), "file")) {}
  std::string resolved;
};
}  // namespace tabv::test
