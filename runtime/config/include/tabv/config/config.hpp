#pragma once
/// @file
/// One strict way to read every configuration file and params struct of tabv.
///
/// A struct lists its fields once, in a `visit` member, each with its unit, range and a one-line
/// doc; the same list drives loading from YAML, validation, printing, defaults and writing back:
///
///     struct PillarSpec {
///       Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
///       double radius_m = 0.5;
///       template <class V>
///       void visit(V& v) {
///         v("center_xy_m", center_xy_m, {"m", {}, {}, "centre in the world frame", config::kRequired});
///         v("radius_m", radius_m, {"m", 0.01, 10.0, "radius"});
///       }
///     };
///     struct Forest {
///       std::uint64_t seed = 1;
///       std::vector<PillarSpec> pillars;
///       template <class V>
///       void visit(V& v) {
///         v("seed", seed, {"", {}, {}, "random seed"});
///         v("pillars", pillars, {"", {}, {}, "the pillars"});
///       }
///       // Optional: constraints between fields, checked after loading and by is_valid().
///       // Writes "<key>: <reason>" (the key relative to this struct) and returns false.
///       bool check_consistency(std::string* error) const;
///     };
///     Forest f = config::load_file<Forest>("forest.yaml");
///
/// Field types: bool, int, std::int64_t, std::uint64_t, double, std::string, enums with an
/// EnumNames specialisation, fixed-size Eigen vectors (a YAML list of N numbers), std::vector of
/// any field type, std::optional of any field type (absent = nullopt), nested structs with a
/// `visit` member (a YAML map), and types with a Leaf specialisation (stored as another field
/// type). An empty key, `v("", sub, {})`, lists a nested struct's fields at this level.
///
/// Errors are tabv::Error with the message "<file>:<line>: key '<path>' <problem>", the path in
/// full ("forest.pillars[3].radius_m"): unknown keys (with the known ones listed), duplicate keys,
/// missing required keys, wrong types, non-finite numbers and values out of range.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "tabv/config/error.hpp"

namespace tabv::config {

/// Marks a field that must be given (Spec::required).
inline constexpr bool kRequired = true;

/// What a field is: unit, inclusive range for numbers (each element of a list), one-line doc.
struct Spec {
  std::string unit;           ///< SI unit ("Hz", "m", "" for none)
  std::optional<double> min;  ///< inclusive lower bound for numbers
  std::optional<double> max;  ///< inclusive upper bound
  std::string doc;            ///< one line for listings (`tabv params`, README tables)
  bool required = false;      ///< the key must be present (otherwise the default stays)
};

/// Names of an enum's values in files. Specialise with
///     template <> struct EnumNames<Mode> {
///       static constexpr std::pair<Mode, const char*> kValues[] = {{Mode::kA, "a"}, {Mode::kB, "b"}};
///     };
template <class E>
struct EnumNames;

/// A type stored in files as another field type (its Repr). Specialise with
///     using Repr = Eigen::Vector2d;
///     static Repr to_repr(const T& value);
///     static std::string from_repr(const Repr& repr, T* value);  // "" or why repr is not valid
template <class T>
struct Leaf;

/// One field of a struct, as listed by describe().
struct Field {
  std::string path;   ///< full key path ("imu.rate_hz", "boxes[].height_m")
  std::string type;   ///< "bool", "int", "double", "string", "double[3]", "double[]", "map", ...
  std::string value;  ///< the value (the default, for a default-constructed struct) as text
  Spec spec;
};

/// Where values come from, for messages: the file, and how a key path is named.
class Source {
 public:
  explicit Source(std::string file) : file_(std::move(file)) {}
  /// `describe(path)` names a key in messages (default: "key 'path'").
  Source(std::string file, std::function<std::string(const std::string&)> describe)
      : file_(std::move(file)), describe_(std::move(describe)) {}

  /// Some top-level keys may come from another file (a component's params_file).
  void set_file_of_key(const std::string& key, const std::string& file) { file_of_key_[key] = file; }

  const std::string& file() const { return file_; }
  /// "<file>:<line>: <describe(path)>" for `node` (the line left out when unknown).
  std::string where(const YAML::Node& node, const std::string& path) const;
  /// Throws tabv::Error "<where(node, path)> <problem>".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& problem) const;

 private:
  std::string file_;
  std::function<std::string(const std::string&)> describe_;
  std::map<std::string, std::string> file_of_key_;
};

// ---- traits --------------------------------------------------------------------------------------

namespace detail {
template <class T, class = void>
struct has_visit : std::false_type {};
struct NullVisitor {
  template <class F>
  void operator()(const char*, F&, const Spec&) {}
};
// (Eigen's matrices have a visit member of their own; they are lists here.)
template <class T>
struct has_visit<T, std::void_t<decltype(std::declval<T&>().visit(std::declval<NullVisitor&>()))>>
    : std::bool_constant<!std::is_base_of_v<Eigen::EigenBase<T>, T>> {};

template <class T, class = void>
struct has_consistency : std::false_type {};
template <class T>
struct has_consistency<T,
                       std::void_t<decltype(std::declval<const T&>().check_consistency(std::declval<std::string*>()))>>
    : std::true_type {};

template <class T, class = void>
struct has_enum_names : std::false_type {};
template <class T>
struct has_enum_names<T, std::void_t<decltype(EnumNames<T>::kValues)>> : std::true_type {};

template <class T, class = void>
struct has_leaf : std::false_type {};
template <class T>
struct has_leaf<T, std::void_t<typename Leaf<T>::Repr>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

template <class T>
struct is_string_map : std::false_type {};
template <class T, class C, class A>
struct is_string_map<std::map<std::string, T, C, A>> : std::true_type {};

template <class T>
struct is_variant : std::false_type {};
template <class... T>
struct is_variant<std::variant<T...>> : std::true_type {};

template <class T>
struct is_fixed_vector : std::false_type {};
template <int N, int O, int MR, int MC>
struct is_fixed_vector<Eigen::Matrix<double, N, 1, O, MR, MC>> : std::bool_constant<(N > 0)> {};

std::string join(const std::string& prefix, const std::string& key);
std::string index(const std::string& path, std::size_t i);
std::string describe_node(const YAML::Node& node);
std::string number_text(double v);
/// "" if `v` is finite and within spec, else the problem ("= 5 is above its maximum 3 Hz").
std::string range_problem(double v, const Spec& spec);
/// A range problem as the reason of "<path>: <reason>" ("5 is above its maximum 3 Hz").
inline std::string without_equals(const std::string& problem) {
  return problem.rfind("= ", 0) == 0 ? problem.substr(2) : problem;
}

// Scalar readers (src/config.cpp). `node` is present; they throw through src.fail.
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, bool* out);
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec,
                 std::int64_t* out);
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, int* out);
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec,
                 std::uint64_t* out);
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, double* out);
void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec,
                 std::string* out);
/// The enum name's index in `names`, or a failure listing them.
std::size_t read_choice(const Source& src, const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& names);
/// Throws on a second occurrence of a key in `map`.
void check_no_duplicates(const Source& src, const YAML::Node& map, const std::string& prefix);
/// Throws on the first key of `map` not in `known`, listing `known`.
void check_known(const Source& src, const YAML::Node& map, const std::string& prefix,
                 const std::vector<std::string>& known);
/// The node of `key` in `map` or an undefined node.
YAML::Node child(const YAML::Node& map, const std::string& key);
/// The deepest node of a key path ("forest.low_height_m", "boxes[2].height_m") found in `map`, or
/// `map` itself: where a message about that key points.
YAML::Node node_at(const YAML::Node& map, const std::string& path);

template <class E>
std::vector<std::string> enum_names() {
  std::vector<std::string> names;
  for (const auto& [value, name] : EnumNames<E>::kValues) names.emplace_back(name);
  return names;
}
template <class E>
const char* enum_name(E e) {
  for (const auto& [value, name] : EnumNames<E>::kValues) {
    if (value == e) return name;
  }
  return "?";
}

/// The YAML node kind a field type is written as, for choosing a variant's alternative.
template <class T>
constexpr YAML::NodeType::value node_kind() {
  if constexpr (is_optional<T>::value) {
    return node_kind<typename T::value_type>();
  } else if constexpr (has_visit<T>::value || is_string_map<T>::value) {
    return YAML::NodeType::Map;
  } else if constexpr (is_vector<T>::value || is_fixed_vector<T>::value) {
    return YAML::NodeType::Sequence;
  } else if constexpr (has_leaf<T>::value) {
    return node_kind<typename Leaf<T>::Repr>();
  } else {
    return YAML::NodeType::Scalar;
  }
}

template <class T>
std::string type_name();

template <class V, std::size_t I = 0>
void read_variant(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, V* out);

template <class T>
struct MapReader;
template <class T>
void read_struct(const Source& src, const YAML::Node& node, const std::string& prefix, T* out);

/// Reads `node` (present) into `out`.
template <class T>
void read_value(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, T* out) {
  if constexpr (std::is_same_v<T, YAML::Node>) {
    out->reset(node);  // passed through as it is (a component's params, read later by its component)
  } else if constexpr (is_optional<T>::value) {
    typename T::value_type v = out->has_value() ? **out : typename T::value_type{};
    read_value(src, node, path, spec, &v);
    *out = std::move(v);
  } else if constexpr (has_visit<T>::value) {
    read_struct(src, node, path, out);
  } else if constexpr (is_variant<T>::value) {
    read_variant(src, node, path, spec, out);
  } else if constexpr (is_string_map<T>::value) {
    if (!node.IsMap()) src.fail(node, path, "expects a map, got " + describe_node(node));
    check_no_duplicates(src, node, path);
    T values;
    for (const auto& kv : node) {
      typename T::mapped_type v{};
      read_value(src, kv.second, join(path, kv.first.Scalar()), spec, &v);
      values.emplace(kv.first.Scalar(), std::move(v));
    }
    *out = std::move(values);
  } else if constexpr (is_vector<T>::value) {
    if (!node.IsSequence()) src.fail(node, path, "expects a list, got " + describe_node(node));
    T values;
    values.reserve(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) {
      typename T::value_type v{};
      read_value(src, node[i], index(path, i), spec, &v);
      values.push_back(std::move(v));
    }
    *out = std::move(values);
  } else if constexpr (is_fixed_vector<T>::value) {
    constexpr int n = T::RowsAtCompileTime;
    if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
      src.fail(node, path, "expects a list of " + std::to_string(n) + " numbers, got " + describe_node(node));
    }
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      read_scalar(src, node[k], index(path, k), spec, &(*out)[i]);
    }
  } else if constexpr (std::is_enum_v<T>) {
    static_assert(has_enum_names<T>::value, "an enum field needs a tabv::config::EnumNames specialisation");
    *out = EnumNames<T>::kValues[read_choice(src, node, path, enum_names<T>())].first;
  } else if constexpr (has_leaf<T>::value) {
    typename Leaf<T>::Repr repr = Leaf<T>::to_repr(*out);
    read_value(src, node, path, spec, &repr);
    const std::string problem = Leaf<T>::from_repr(repr, out);
    if (!problem.empty()) src.fail(node, path, problem);
  } else {
    read_scalar(src, node, path, spec, out);
  }
}

/// A variant takes the first alternative written as the node's kind (scalar, list or map).
template <class V, std::size_t I>
void read_variant(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, V* out) {
  if constexpr (I == std::variant_size_v<V>) {
    src.fail(node, path, "expects " + type_name<V>() + ", got " + describe_node(node));
  } else {
    using Alt = std::variant_alternative_t<I, V>;
    if (node.Type() == node_kind<Alt>()) {
      Alt value{};
      read_value(src, node, path, spec, &value);
      *out = std::move(value);
    } else {
      read_variant<V, I + 1>(src, node, path, spec, out);
    }
  }
}

/// Collects a struct's keys (those of fields merged with an empty key included).
struct KeyLister {
  std::vector<std::string> keys;
  template <class F>
  void operator()(const char* key, F& field, const Spec& = {}) {
    if constexpr (has_visit<F>::value) {
      if (key[0] == '\0') {
        field.visit(*this);
        return;
      }
    }
    keys.emplace_back(key);
  }
};

/// Visits a struct's fields and reads those present in a YAML map.
template <class T>
struct MapReader {
  const Source& src;
  const YAML::Node& map;
  std::string prefix;

  template <class F>
  void operator()(const char* key, F& field, const Spec& spec = {}) {
    if constexpr (has_visit<F>::value) {
      if (key[0] == '\0') {  // the nested struct's fields at this level
        field.visit(*this);
        return;
      }
    }
    const YAML::Node node = child(map, key);
    if (!node.IsDefined()) {
      if (spec.required) src.fail(map, join(prefix, key), "is required");
      return;
    }
    read_value(src, node, join(prefix, key), spec, &field);
  }
};

template <class T>
void fail_consistency(const Source& src, const YAML::Node& map, const std::string& prefix, const std::string& error) {
  const std::size_t colon = error.find(": ");
  const std::string key = colon == std::string::npos ? std::string() : error.substr(0, colon);
  const std::string why = colon == std::string::npos ? error : error.substr(colon + 2);
  src.fail(node_at(map, key), key.empty() ? (prefix.empty() ? std::string("(top level)") : prefix) : join(prefix, key),
           why);
}

/// Reads a YAML map into a struct with a visit member (a null node leaves the defaults).
template <class T>
void read_struct(const Source& src, const YAML::Node& node, const std::string& prefix, T* out) {
  if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
    src.fail(node, prefix.empty() ? "(top level)" : prefix, "expects a map, got " + describe_node(node));
  }
  const YAML::Node map = node.IsMap() ? node : YAML::Node(YAML::NodeType::Map);
  check_no_duplicates(src, map, prefix);
  // Unknown keys first: a misspelt key is the cause when a required one then seems missing.
  KeyLister lister;
  T probe = *out;
  probe.visit(lister);
  check_known(src, map, prefix, lister.keys);
  MapReader<T> reader{src, map, prefix};
  out->visit(reader);
  if constexpr (has_consistency<T>::value) {
    std::string error;
    if (!out->check_consistency(&error)) fail_consistency<T>(src, map, prefix, error);
  }
}

// ---- describe --------------------------------------------------------------------------------------

template <class V, std::size_t... I>
std::string variant_type_name(std::index_sequence<I...>) {
  std::string s;
  ((s += (I == 0 ? "" : " or ") + type_name<std::variant_alternative_t<I, V>>()), ...);
  return s;
}

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, YAML::Node>) {
    return "any";
  } else if constexpr (is_variant<T>::value) {
    return variant_type_name<T>(std::make_index_sequence<std::variant_size_v<T>>{});
  } else if constexpr (is_string_map<T>::value) {
    return "map of " + type_name<typename T::mapped_type>();
  } else if constexpr (is_optional<T>::value) {
    return type_name<typename T::value_type>();
  } else if constexpr (has_visit<T>::value) {
    return "map";
  } else if constexpr (is_vector<T>::value) {
    return type_name<typename T::value_type>() + "[]";
  } else if constexpr (is_fixed_vector<T>::value) {
    return "double[" + std::to_string(T::RowsAtCompileTime) + "]";
  } else if constexpr (std::is_enum_v<T>) {
    std::string s;
    for (const std::string& n : enum_names<T>()) s += (s.empty() ? "" : "|") + n;
    return s;
  } else if constexpr (has_leaf<T>::value) {
    return type_name<typename Leaf<T>::Repr>();
  } else if constexpr (std::is_same_v<T, bool>) {
    return "bool";
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return "uint";
  } else if constexpr (std::is_integral_v<T>) {
    return "int";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "double";
  } else {
    static_assert(std::is_same_v<T, std::string>, "unsupported config field type");
    return "string";
  }
}

template <class T>
std::string value_text(const T& v) {
  if constexpr (std::is_same_v<T, YAML::Node>) {
    return v.IsDefined() && !v.IsNull() ? "(given)" : "(none)";
  } else if constexpr (is_variant<T>::value) {
    return std::visit([](const auto& alt) { return value_text(alt); }, v);
  } else if constexpr (is_string_map<T>::value) {
    return "(" + std::to_string(v.size()) + " entries)";
  } else if constexpr (has_visit<T>::value) {
    return "";  // its fields are listed on their own
  } else if constexpr (is_optional<T>::value) {
    return v ? value_text(*v) : std::string("(none)");
  } else if constexpr (is_vector<T>::value) {
    if constexpr (has_visit<typename T::value_type>::value) {
      return "(" + std::to_string(v.size()) + " items)";
    } else {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + value_text(v[i]);
      return s + "]";
    }
  } else if constexpr (is_fixed_vector<T>::value) {
    std::string s = "[";
    for (int i = 0; i < T::RowsAtCompileTime; ++i) s += (i ? ", " : "") + number_text(v[i]);
    return s + "]";
  } else if constexpr (std::is_enum_v<T>) {
    return enum_name(v);
  } else if constexpr (has_leaf<T>::value) {
    return value_text(Leaf<T>::to_repr(v));
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return number_text(v);
  } else {
    return v;
  }
}

struct Describer {
  std::string prefix;
  std::vector<Field>* out;

  template <class F>
  void operator()(const char* key, F& field, const Spec& spec = {}) {
    if constexpr (has_visit<F>::value) {
      if (key[0] == '\0') {
        field.visit(*this);
        return;
      }
    }
    const std::string path = join(prefix, key);
    out->push_back({path, type_name<F>(), value_text(field), spec});
    using Inner = std::conditional_t<is_optional<F>::value, typename optional_value<F>::type, F>;
    if constexpr (has_visit<Inner>::value) {
      Inner sub = inner_value(field);
      Describer d{path, out};
      sub.visit(d);
    } else if constexpr (is_vector<Inner>::value) {
      if constexpr (has_visit<typename Inner::value_type>::value) {
        typename Inner::value_type item{};
        Describer d{path + "[]", out};
        item.visit(d);
      }
    }
  }

  template <class F>
  struct optional_value {
    using type = F;
  };
  template <class F>
  struct optional_value<std::optional<F>> {
    using type = F;
  };
  template <class F>
  static auto inner_value(const F& field) {
    if constexpr (is_optional<F>::value) {
      return field ? *field : typename F::value_type{};
    } else {
      return field;
    }
  }
};

// ---- validation ------------------------------------------------------------------------------------

template <class T>
std::string check_struct(const T& value, const std::string& prefix);

template <class F>
std::string check_value(const F& field, const std::string& path, const Spec& spec) {
  if constexpr (std::is_same_v<F, YAML::Node>) {
    return "";
  } else if constexpr (is_variant<F>::value) {
    return std::visit([&](const auto& alt) { return check_value(alt, path, spec); }, field);
  } else if constexpr (is_string_map<F>::value) {
    for (const auto& [k, v] : field) {
      std::string e = check_value(v, join(path, k), spec);
      if (!e.empty()) return e;
    }
    return "";
  } else if constexpr (is_optional<F>::value) {
    return field ? check_value(*field, path, spec) : std::string();
  } else if constexpr (has_visit<F>::value) {
    return check_struct(field, path);
  } else if constexpr (is_vector<F>::value) {
    for (std::size_t i = 0; i < field.size(); ++i) {
      std::string e = check_value(field[i], index(path, i), spec);
      if (!e.empty()) return e;
    }
    return "";
  } else if constexpr (is_fixed_vector<F>::value) {
    for (int i = 0; i < F::RowsAtCompileTime; ++i) {
      std::string e = range_problem(field[i], spec);
      if (!e.empty()) return index(path, static_cast<std::size_t>(i)) + ": " + without_equals(e);
    }
    return "";
  } else if constexpr (has_leaf<F>::value) {
    return check_value(Leaf<F>::to_repr(field), path, spec);
  } else if constexpr (std::is_arithmetic_v<F> && !std::is_same_v<F, bool>) {
    const std::string e = range_problem(static_cast<double>(field), spec);
    return e.empty() ? e : path + ": " + without_equals(e);
  } else {
    return "";
  }
}

struct Checker {
  std::string prefix;
  std::string error;
  template <class F>
  void operator()(const char* key, F& field, const Spec& spec = {}) {
    if (!error.empty()) return;
    if constexpr (has_visit<F>::value) {
      if (key[0] == '\0') {
        field.visit(*this);
        return;
      }
    }
    error = check_value(field, join(prefix, key), spec);
  }
};

template <class T>
std::string check_struct(const T& value, const std::string& prefix) {
  T copy = value;  // visit() is a mutating member (it is also the loader's entry point)
  Checker checker{prefix, {}};
  copy.visit(checker);
  if (!checker.error.empty()) return checker.error;
  if constexpr (has_consistency<T>::value) {
    std::string e;
    if (!value.check_consistency(&e)) return prefix.empty() ? e : prefix + "." + e;
  }
  return "";
}

// ---- writing ---------------------------------------------------------------------------------------

template <class F>
YAML::Node to_node(const F& field);

struct Writer {
  YAML::Node* map;
  template <class F>
  void operator()(const char* key, F& field, const Spec& = {}) {
    if constexpr (has_visit<F>::value) {
      if (key[0] == '\0') {
        field.visit(*this);
        return;
      }
    }
    if constexpr (is_optional<F>::value) {
      if (!field) return;
    }
    (*map)[key] = to_node(field);
  }
};

template <class F>
YAML::Node to_node(const F& field) {
  if constexpr (std::is_same_v<F, YAML::Node>) {
    return field;
  } else if constexpr (is_variant<F>::value) {
    return std::visit([](const auto& alt) { return to_node(alt); }, field);
  } else if constexpr (is_string_map<F>::value) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : field) map[k] = to_node(v);
    return map;
  } else if constexpr (is_optional<F>::value) {
    return to_node(*field);
  } else if constexpr (has_visit<F>::value) {
    YAML::Node map(YAML::NodeType::Map);
    F copy = field;
    Writer w{&map};
    copy.visit(w);
    return map;
  } else if constexpr (is_vector<F>::value) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& v : field) list.push_back(to_node(v));
    return list;
  } else if constexpr (is_fixed_vector<F>::value) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (int i = 0; i < F::RowsAtCompileTime; ++i) list.push_back(number_text(field[i]));
    return list;
  } else if constexpr (std::is_enum_v<F>) {
    return YAML::Node(std::string(enum_name(field)));
  } else if constexpr (has_leaf<F>::value) {
    return to_node(Leaf<F>::to_repr(field));
  } else if constexpr (std::is_floating_point_v<F>) {
    return YAML::Node(number_text(field));
  } else {
    return YAML::Node(field);
  }
}

}  // namespace detail

// ---- the API -----------------------------------------------------------------------------------------

/// Parses YAML text; a syntax error is "<name>:<line>: YAML syntax error: <what>".
YAML::Node parse_text(const std::string& text, const std::string& name);
/// Largest configuration file parse_file() reads (graph, params, world, goal, trajectory files).
inline constexpr std::size_t kMaxFileBytes = 64u << 20;
/// Reads and parses a regular file of at most kMaxFileBytes; "<path>: cannot open <what>" when it
/// cannot be read, "<path>: <what> is not a regular file" for a device, FIFO or directory.
YAML::Node parse_file(const std::string& path, const std::string& what = "file");

/// Loads a struct from a YAML map (a null or absent node gives the defaults). `prefix` is the key
/// path of `node` inside its file ("" for the top level).
template <class T>
T load_node(const YAML::Node& node, const Source& src, const std::string& prefix = "") {
  T value;
  detail::read_struct(src, node, prefix, &value);
  return value;
}
/// Loads a struct from YAML text; `name` is the file name used in messages.
template <class T>
T load_text(const std::string& text, const std::string& name) {
  return load_node<T>(parse_text(text, name), Source(name));
}
/// Loads a struct from a YAML file.
template <class T>
T load_file(const std::string& path, const std::string& what = "file") {
  return load_node<T>(parse_file(path, what), Source(path));
}

/// Reads one field given its node (present), as a struct's field would be read.
template <class F>
void read_field(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, F* out) {
  detail::read_value(src, node, path, spec, out);
}

/// Every field of `value` (defaults for a default-constructed struct), nested ones included.
template <class T>
std::vector<Field> describe(const T& value = T{}) {
  std::vector<Field> fields;
  T copy = value;
  detail::Describer d{"", &fields};
  copy.visit(d);
  return fields;
}

/// Ranges of every number and each struct's check_consistency(), nested ones included. On failure
/// writes "<path>: <problem>" ("imu.rate_hz: 0 is below its minimum 1 Hz") to *error (when not
/// null) and returns false.
template <class T>
bool is_valid(const T& value, std::string* error) {
  std::string e = detail::check_struct(value, "");
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

/// The struct as a YAML map (every field, optional ones when set).
template <class T>
YAML::Node to_yaml(const T& value) {
  return detail::to_node(value);
}

/// A Markdown table of fields: | key | type | default | unit | range | description |.
std::string markdown_table(const std::vector<Field>& fields);
/// An aligned plain-text table of the same columns.
std::string text_table(const std::vector<Field>& fields);
/// "[min, max]", "[min, inf)", "" for a field's range.
std::string range_text(const Spec& spec);

}  // namespace tabv::config
