#pragma once
// Strict YAML reading for the sim's files: unknown keys and wrong types are errors that name the
// file, the line and the full key path ("forest.pillar_density_per_m2", "boxes[2].height_m").
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tabv::sim::detail {

class YamlContext {
 public:
  explicit YamlContext(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& problem) const {
    std::ostringstream os;
    os << file_;
    if (node.IsDefined() && node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
    os << ": key '" << key << "': " << problem;
    throw std::runtime_error(os.str());
  }

  // Throws if `map` is not a map or has a key not in `allowed`. `prefix` is the key path of map.
  void check_keys(const YAML::Node& map, const std::string& prefix, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(map, prefix.empty() ? "<root>" : prefix, "must be a map");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::ostringstream list;
        for (const char* a : allowed) list << (list.tellp() > 0 ? ", " : "") << a;
        fail(kv.first, join(prefix, k), "unknown key (allowed: " + list.str() + ")");
      }
    }
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  double as_double(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    return v;
  }

  long long as_int(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be an integer");
    try {
      return n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(n, key, "must be an integer, got '" + n.Scalar() + "'");
    }
  }

  std::uint64_t as_uint64(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a non-negative integer");
    const std::string& s = n.Scalar();
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
      fail(n, key, "must be a non-negative integer, got '" + s + "'");
    }
    try {
      return std::stoull(s);
    } catch (const std::exception&) {
      fail(n, key, "integer out of range: '" + s + "'");
    }
  }

  bool as_bool(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, key, "must be true or false, got '" + n.Scalar() + "'");
    }
  }

  std::string as_string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a string");
    return n.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> as_vector(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != N) {
      fail(n, key, "must be a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      v[i] = as_double(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
    }
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace tabv::sim::detail
