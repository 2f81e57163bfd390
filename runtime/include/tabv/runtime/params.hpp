#pragma once
/// Typed component parameters with defaults, loaded strictly from YAML.
///
/// A component declares every parameter it reads, with its default, unit and range. After the
/// constructor, the runtime calls check_all_declared(): a key in the graph file that no code
/// declared is an error naming the file, the line, the component and the known keys.
///
/// Params are best kept in a struct listed once, for loading, validation and printing:
///
///     struct TalkerParams {
///       double rate_hz = 10.0;
///       std::string text = "hello";
///       template <class V> void visit(V& v) {
///         v("rate_hz", rate_hz, {"Hz", 0.1, 1000.0, "publish rate"});
///         v("text", text, {"", {}, {}, "text sent in each message"});
///       }
///     };
///     TalkerParams p = ctx.params().load<TalkerParams>();
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tabv/config/config.hpp"

namespace tabv {

/// Unit, range and doc of a param (the config loader's field spec).
using ParamSpec = config::Spec;

/// What was declared, for printing a component's parameters.
struct DeclaredParam {
  std::string key;
  std::string type;        ///< "bool", "int", "double", "string", "double[]", ... (config::Field types)
  std::string value;       ///< the value in effect, as text
  bool from_file = false;  ///< true if the graph file set it
  ParamSpec spec;
};

/// A component's params: the merged map of the graph file's `params` and `params_file`, read
/// through the config loader (tabv/config/config.hpp) with messages that name the component.
class ParamSet {
 public:
  /// `values` is a YAML map (or null: no params given); `owner` the component's full name, used in
  /// messages; `source` the file the map came from.
  /// `key_sources` names another file for some keys (those that came from a params file).
  ParamSet(YAML::Node values, std::string owner, std::string source,
           std::map<std::string, std::string> key_sources = {});
  ParamSet() : ParamSet(YAML::Node(), "<none>", "<none>") {}

  /// Declares `key` and returns its value, or `default_value` when not given. Any config field type
  /// (bool, int, double, string, lists, Eigen vectors, enums, structs with visit). Throws
  /// tabv::Error if the value has the wrong type or is out of range.
  template <class T>
  T get(const std::string& key, const T& default_value, const ParamSpec& spec = {}) {
    const YAML::Node node = find(key);
    T value = default_value;
    if (node.IsDefined()) {
      config::read_field(source_, node, key, spec, &value);
    } else if (spec.required) {
      throw Error(where(key) + " is required");
    }
    declare(key, config::detail::type_name<T>(), config::detail::value_text(value), node.IsDefined(), spec);
    return value;
  }
  std::string get(const std::string& key, const char* default_value, const ParamSpec& spec = {}) {
    return get<std::string>(key, default_value, spec);
  }

  /// Loads a params struct with a `visit` member (see the file comment).
  template <class P>
  P load() {
    P p;
    Loader loader{*this};
    p.visit(loader);
    return p;
  }

  /// Throws tabv::Error naming the first key that was given but never declared.
  void check_all_declared() const;

  const std::vector<DeclaredParam>& declared() const { return declared_; }
  const std::string& owner() const { return owner_; }
  const std::string& source() const { return source_.file(); }
  /// "file:line: component '/x': param 'key'" — the start of every message about `key`.
  std::string where(const std::string& key) const;

 private:
  struct Loader {
    ParamSet& set;
    template <class T>
    void operator()(const char* key, T& field, const ParamSpec& spec = {}) {
      if constexpr (config::detail::has_visit<T>::value) {
        if (key[0] == '\0') {  // a nested struct's fields at this level
          field.visit(*this);
          return;
        }
      }
      field = set.get(key, field, spec);
    }
  };
  /// The value node of `key` (undefined when not given); throws if `key` was declared before.
  YAML::Node find(const std::string& key);
  void declare(const std::string& key, const std::string& type, const std::string& value, bool from_file,
               const ParamSpec& spec);

  YAML::Node values_;
  std::string owner_;
  config::Source source_;
  std::vector<DeclaredParam> declared_;
};

}  // namespace tabv
