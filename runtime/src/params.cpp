#include "tabv/runtime/params.hpp"

#include "tabv/runtime/error.hpp"

namespace tabv {

ParamSet::ParamSet(YAML::Node values, std::string owner, std::string source,
                   std::map<std::string, std::string> key_sources)
    : values_(std::move(values)),
      owner_(std::move(owner)),
      source_(std::move(source),
              [owner = owner_](const std::string& path) { return "component '" + owner + "': param '" + path + "'"; }) {
  for (const auto& [key, file] : key_sources) source_.set_file_of_key(key, file);
  if (values_ && !values_.IsNull() && !values_.IsMap()) {
    throw Error(source_.file() + ":" + std::to_string(values_.Mark().line + 1) + ": component '" + owner_ +
                "': params must be a map of name: value, got " + config::detail::describe_node(values_));
  }
}

std::string ParamSet::where(const std::string& key) const {
  YAML::Node at;  // the key's own node, for its line
  if (values_ && values_.IsMap()) {
    for (const auto& kv : values_) {
      if (kv.first.Scalar() == key) at.reset(kv.first);
    }
  }
  return source_.where(at, key);
}

YAML::Node ParamSet::find(const std::string& key) {
  for (const auto& d : declared_) {
    if (d.key == key) throw Error(where(key) + " is declared twice by the component");
  }
  return config::detail::child(values_, key);
}

void ParamSet::declare(const std::string& key, const std::string& type, const std::string& value, bool from_file,
                       const ParamSpec& spec) {
  declared_.push_back({key, type, value, from_file, spec});
}

void ParamSet::check_all_declared() const {
  if (!values_ || !values_.IsMap()) return;
  for (const auto& kv : values_) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const auto& d : declared_) known = known || d.key == key;
    if (!known) {
      std::string names;
      for (const auto& d : declared_) names += (names.empty() ? "" : ", ") + d.key;
      throw Error(where(key) + " is unknown (known params: " + (names.empty() ? "none" : names) + ")");
    }
  }
}

}  // namespace tabv
