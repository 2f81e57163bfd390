#include "tabv/runtime/params.hpp"

#include <cerrno>
#include <cmath>
#include <sstream>

#include "tabv/runtime/error.hpp"

namespace tabv {

namespace {
// strtod plus YAML's spellings of the special values (.nan, .inf, -.inf).
bool parse_double(const std::string& s, double* out) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    *out = std::nan("");
    return true;
  }
  if (s == ".inf" || s == "+.inf" || s == ".Inf") {
    *out = HUGE_VAL;
    return true;
  }
  if (s == "-.inf" || s == "-.Inf") {
    *out = -HUGE_VAL;
    return true;
  }
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}
}  // namespace

ParamSet::ParamSet(YAML::Node values, std::string owner, std::string source,
                   std::map<std::string, std::string> key_sources)
    : values_(std::move(values)),
      owner_(std::move(owner)),
      source_(std::move(source)),
      key_sources_(std::move(key_sources)) {
  if (values_ && !values_.IsNull() && !values_.IsMap()) {
    throw Error(source_ + ":" + std::to_string(values_.Mark().line + 1) + ": component '" + owner_ +
                "': params must be a map of name: value, got " + describe(values_));
  }
}

std::string ParamSet::where(const std::string& key) const {
  std::string line;
  if (values_ && values_.IsMap()) {
    for (const auto& kv : values_) {
      if (kv.first.Scalar() == key) line = ":" + std::to_string(kv.first.Mark().line + 1);
    }
  }
  auto it = key_sources_.find(key);
  const std::string& source = it == key_sources_.end() ? source_ : it->second;
  return source + line + ": component '" + owner_ + "': param '" + key + "'";
}

std::optional<YAML::Node> ParamSet::find(const std::string& key) {
  for (const auto& d : declared_) {
    if (d.key == key) throw Error(where(key) + " is declared twice by the component");
  }
  if (!values_ || !values_.IsMap()) return std::nullopt;
  for (const auto& kv : values_) {
    if (kv.first.Scalar() == key) return kv.second;
  }
  return std::nullopt;
}

void ParamSet::declare(const std::string& key, const std::string& type, const std::string& value, bool from_file,
                       const ParamSpec& spec) {
  declared_.push_back({key, type, value, from_file, spec});
}

void ParamSet::check_range(const std::string& key, double value, const ParamSpec& spec) const {
  if (!std::isfinite(value)) throw Error(where(key) + " must be finite, got " + number_text(value));
  if (spec.min && value < *spec.min) {
    throw Error(where(key) + " = " + number_text(value) + " is below its minimum " + number_text(*spec.min) +
                (spec.unit.empty() ? "" : " " + spec.unit));
  }
  if (spec.max && value > *spec.max) {
    throw Error(where(key) + " = " + number_text(value) + " is above its maximum " + number_text(*spec.max) +
                (spec.unit.empty() ? "" : " " + spec.unit));
  }
}

bool ParamSet::get(const std::string& key, bool default_value, const ParamSpec& spec) {
  const std::optional<YAML::Node> found = find(key);
  const YAML::Node node = found ? *found : YAML::Node();
  bool value = default_value;
  if (found) {
    const std::string& s = node.IsScalar() ? node.Scalar() : std::string();
    if (node.IsScalar() && (s == "true" || s == "True" || s == "TRUE")) {
      value = true;
    } else if (node.IsScalar() && (s == "false" || s == "False" || s == "FALSE")) {
      value = false;
    } else {
      throw Error(where(key) + " expects true or false, got " + describe(node));
    }
  }
  declare(key, "bool", value ? "true" : "false", found.has_value(), spec);
  return value;
}

int64_t ParamSet::get(const std::string& key, int64_t default_value, const ParamSpec& spec) {
  const std::optional<YAML::Node> found = find(key);
  const YAML::Node node = found ? *found : YAML::Node();
  int64_t value = default_value;
  if (found) {
    if (!node.IsScalar()) throw Error(where(key) + " expects an integer, got " + describe(node));
    const std::string& s = node.Scalar();
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno != 0) {
      throw Error(where(key) + " expects an integer, got " + describe(node));
    }
    value = v;
  }
  check_range(key, static_cast<double>(value), spec);
  declare(key, "int", std::to_string(value), found.has_value(), spec);
  return value;
}

int ParamSet::get(const std::string& key, int default_value, const ParamSpec& spec) {
  ParamSpec bounded = spec;
  if (!bounded.min) bounded.min = -2147483648.0;
  if (!bounded.max) bounded.max = 2147483647.0;
  return static_cast<int>(get(key, static_cast<int64_t>(default_value), bounded));
}

double ParamSet::get(const std::string& key, double default_value, const ParamSpec& spec) {
  const std::optional<YAML::Node> found = find(key);
  const YAML::Node node = found ? *found : YAML::Node();
  double value = default_value;
  if (found) {
    if (!node.IsScalar()) throw Error(where(key) + " expects a number, got " + describe(node));
    if (!parse_double(node.Scalar(), &value)) {
      throw Error(where(key) + " expects a number, got " + describe(node));
    }
  }
  check_range(key, value, spec);
  declare(key, "double", number_text(value), found.has_value(), spec);
  return value;
}

std::string ParamSet::get(const std::string& key, const std::string& default_value, const ParamSpec& spec) {
  const std::optional<YAML::Node> found = find(key);
  const YAML::Node node = found ? *found : YAML::Node();
  std::string value = default_value;
  if (found) {
    if (!node.IsScalar()) throw Error(where(key) + " expects a string, got " + describe(node));
    value = node.Scalar();
  }
  declare(key, "string", value, found.has_value(), spec);
  return value;
}

std::string ParamSet::get(const std::string& key, const char* default_value, const ParamSpec& spec) {
  return get(key, std::string(default_value), spec);
}

std::vector<double> ParamSet::get(const std::string& key, const std::vector<double>& default_value,
                                  const ParamSpec& spec) {
  const std::optional<YAML::Node> found = find(key);
  const YAML::Node node = found ? *found : YAML::Node();
  std::vector<double> value = default_value;
  if (found) {
    if (!node.IsSequence()) throw Error(where(key) + " expects a list of numbers, got " + describe(node));
    value.clear();
    for (const auto& item : node) {
      double v = 0.0;
      if (!item.IsScalar() || !parse_double(item.Scalar(), &v)) {
        throw Error(where(key) + " expects a list of numbers, got the element " + describe(item));
      }
      value.push_back(v);
    }
  }
  std::string text = "[";
  for (size_t i = 0; i < value.size(); ++i) {
    check_range(key, value[i], spec);
    text += (i ? ", " : "") + number_text(value[i]);
  }
  declare(key, "double[]", text + "]", found.has_value(), spec);
  return value;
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
