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
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tabv {

struct ParamSpec {
  std::string unit;           ///< SI unit ("Hz", "m", "" for none)
  std::optional<double> min;  ///< inclusive lower bound for numbers (and sizes of lists)
  std::optional<double> max;  ///< inclusive upper bound
  std::string doc;            ///< one line for `--help`-style listings
};

/// What was declared, for printing a component's parameters.
struct DeclaredParam {
  std::string key;
  std::string type;        ///< "bool", "int", "double", "string", "double[]"
  std::string value;       ///< the value in effect, as text
  bool from_file = false;  ///< true if the graph file set it
  ParamSpec spec;
};

class ParamSet {
 public:
  /// `values` is a YAML map (or null: no params given); `owner` the component's full name, used in
  /// messages; `source` the file the map came from.
  /// `key_sources` names another file for some keys (those that came from a params file).
  ParamSet(YAML::Node values, std::string owner, std::string source,
           std::map<std::string, std::string> key_sources = {});
  ParamSet() : ParamSet(YAML::Node(), "<none>", "<none>") {}

  /// Declares `key` and returns its value, or `default_value` when not given. Throws tabv::Error if
  /// the value has the wrong type or is out of range.
  bool get(const std::string& key, bool default_value, const ParamSpec& spec = {});
  int64_t get(const std::string& key, int64_t default_value, const ParamSpec& spec = {});
  int get(const std::string& key, int default_value, const ParamSpec& spec = {});
  double get(const std::string& key, double default_value, const ParamSpec& spec = {});
  std::string get(const std::string& key, const std::string& default_value, const ParamSpec& spec = {});
  std::string get(const std::string& key, const char* default_value, const ParamSpec& spec = {});
  std::vector<double> get(const std::string& key, const std::vector<double>& default_value, const ParamSpec& spec = {});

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
  const std::string& source() const { return source_; }
  /// "file:line: component '/x': param 'key'" — the start of every message about `key`.
  std::string where(const std::string& key) const;

 private:
  struct Loader {
    ParamSet& set;
    template <class T>
    void operator()(const std::string& key, T& field, const ParamSpec& spec = {}) {
      field = set.get(key, field, spec);
    }
  };
  std::optional<YAML::Node> find(const std::string& key);
  void declare(const std::string& key, const std::string& type, const std::string& value, bool from_file,
               const ParamSpec& spec);
  void check_range(const std::string& key, double value, const ParamSpec& spec) const;

  YAML::Node values_;
  std::string owner_;
  std::string source_;
  std::map<std::string, std::string> key_sources_;
  std::vector<DeclaredParam> declared_;
};

}  // namespace tabv
