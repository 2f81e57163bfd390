#include "tabv/config/config.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace tabv::config {

std::string Source::where(const YAML::Node& node, const std::string& path) const {
  // A top-level key may come from another file (a params_file merged into a graph's params).
  const std::string head = path.substr(0, path.find_first_of(".["));
  const auto it = file_of_key_.find(head);
  std::string s = it == file_of_key_.end() ? file_ : it->second;
  if (node.IsDefined() && node.Mark().line >= 0) s += ":" + std::to_string(node.Mark().line + 1);
  s += ": ";
  s += describe_ ? describe_(path) : "key '" + path + "'";
  return s;
}

void Source::fail(const YAML::Node& node, const std::string& path, const std::string& problem) const {
  throw Error(where(node, path) + " " + problem);
}

namespace detail {

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : key.empty() ? prefix : prefix + "." + key;
}

std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

std::string number_text(double v) {
  // The shortest of 15 and 17 significant digits that reads back as the same double: short for
  // people ("0.1"), exact for files written by tools.
  std::ostringstream os;
  os.precision(15);
  os << v;
  if (std::isfinite(v) && std::strtod(os.str().c_str(), nullptr) != v) {
    os.str("");
    os.precision(17);
    os << v;
  }
  return os.str();
}

std::string range_problem(double v, const Spec& spec) {
  if (!std::isfinite(v)) return "must be finite, got " + number_text(v);
  const std::string unit = spec.unit.empty() ? "" : " " + spec.unit;
  if (spec.min && v < *spec.min)
    return "= " + number_text(v) + " is below its minimum " + number_text(*spec.min) + unit;
  if (spec.max && v > *spec.max)
    return "= " + number_text(v) + " is above its maximum " + number_text(*spec.max) + unit;
  return "";
}

namespace {

// strtod plus YAML's spellings of the special values (.nan, .inf, -.inf), so that a non-finite
// value is reported as such rather than as "not a number".
bool parse_double(const std::string& s, double* out) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == "+.Inf" || s == ".INF") {
    *out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") {
    *out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(s.c_str(), &end);
  // strtod also reads "nan", "inf" and hex floats; a YAML file spells those .nan and .inf.
  if (*end != '\0') return false;
  for (char c : s) {
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') return false;
  }
  return true;
}

void check_range(const Source& src, const YAML::Node& node, const std::string& path, double v, const Spec& spec) {
  const std::string problem = range_problem(v, spec);
  if (!problem.empty()) src.fail(node, path, problem);
}

std::int64_t parse_integer(const Source& src, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) src.fail(node, path, "expects an integer, got " + describe_node(node));
  const std::string& s = node.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || std::isspace(static_cast<unsigned char>(s[0]))) {
    src.fail(node, path, "expects an integer, got " + describe_node(node));
  }
  if (errno == ERANGE) src.fail(node, path, "integer out of range: " + describe_node(node));
  return v;
}

}  // namespace

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec&, bool* out) {
  const std::string s = node.IsScalar() ? node.Scalar() : std::string();
  if (node.IsScalar() && (s == "true" || s == "True" || s == "TRUE")) {
    *out = true;
  } else if (node.IsScalar() && (s == "false" || s == "False" || s == "FALSE")) {
    *out = false;
  } else {
    src.fail(node, path, "expects true or false, got " + describe_node(node));
  }
}

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec,
                 std::int64_t* out) {
  const std::int64_t v = parse_integer(src, node, path);
  check_range(src, node, path, static_cast<double>(v), spec);
  *out = v;
}

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, int* out) {
  const std::int64_t v = parse_integer(src, node, path);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    src.fail(node, path, "integer out of range: " + describe_node(node));
  }
  check_range(src, node, path, static_cast<double>(v), spec);
  *out = static_cast<int>(v);
}

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec,
                 std::uint64_t* out) {
  const std::string s = node.IsScalar() ? node.Scalar() : std::string();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
    src.fail(node, path, "expects a non-negative integer, got " + describe_node(node));
  }
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) src.fail(node, path, "integer out of range: " + describe_node(node));
  check_range(src, node, path, static_cast<double>(v), spec);
  *out = v;
}

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec& spec, double* out) {
  double v = 0.0;
  if (!node.IsScalar() || !parse_double(node.Scalar(), &v)) {
    src.fail(node, path, "expects a number, got " + describe_node(node));
  }
  check_range(src, node, path, v, spec);
  *out = v;
}

void read_scalar(const Source& src, const YAML::Node& node, const std::string& path, const Spec&, std::string* out) {
  if (!node.IsScalar()) src.fail(node, path, "expects a string, got " + describe_node(node));
  *out = node.Scalar();
}

std::size_t read_choice(const Source& src, const YAML::Node& node, const std::string& path,
                        const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  if (node.IsScalar()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (node.Scalar() == names[i]) return i;
    }
  }
  src.fail(node, path, "expects " + list + ", got " + describe_node(node));
}

void check_no_duplicates(const Source& src, const YAML::Node& map, const std::string& prefix) {
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) src.fail(kv.first, join(prefix, "(key)"), "must be a plain name");
    if (!seen.insert(kv.first.Scalar()).second) src.fail(kv.first, join(prefix, kv.first.Scalar()), "is given twice");
  }
}

void check_known(const Source& src, const YAML::Node& map, const std::string& prefix,
                 const std::vector<std::string>& known) {
  for (const auto& kv : map) {
    const std::string& key = kv.first.Scalar();
    bool ok = false;
    for (const std::string& k : known) ok = ok || k == key;
    if (ok) continue;
    std::string names;
    for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
    src.fail(kv.first, join(prefix, key), "is unknown (known keys: " + (names.empty() ? "none" : names) + ")");
  }
}

YAML::Node child(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node node_at(const YAML::Node& map, const std::string& path) {
  YAML::Node at = map;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) break;
      const std::size_t k = std::strtoul(path.c_str() + i + 1, nullptr, 10);
      if (!at.IsSequence() || k >= at.size()) break;
      at.reset(at[k]);  // (operator= would write into the tree)
      i = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const YAML::Node next = child(at, path.substr(i, end == std::string::npos ? std::string::npos : end - i));
    if (!next.IsDefined()) break;
    at.reset(next);
    i = end == std::string::npos ? path.size() : end;
  }
  return at;
}

}  // namespace detail

YAML::Node parse_text(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

YAML::Node parse_file(const std::string& path, const std::string& what) {
  // A regular file of bounded size only: /dev/zero or a FIFO would be read for ever.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw Error(path + ": cannot open " + what);
  if (!std::filesystem::is_regular_file(st)) throw Error(path + ": " + what + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open " + what);
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes)
      throw Error(path + ": " + what + " is larger than the " + std::to_string(kMaxFileBytes) +
                  " bytes a configuration file may have");
  }
  return parse_text(text, path);
}

std::string range_text(const Spec& spec) {
  if (!spec.min && !spec.max) return "";
  return (spec.min ? "[" + detail::number_text(*spec.min) : std::string("(-inf")) + ", " +
         (spec.max ? detail::number_text(*spec.max) + "]" : std::string("inf)"));
}

namespace {
std::vector<std::vector<std::string>> rows_of(const std::vector<Field>& fields) {
  std::vector<std::vector<std::string>> rows;
  for (const Field& f : fields) {
    rows.push_back(
        {f.path, f.type, f.spec.required ? "(required)" : f.value, f.spec.unit, range_text(f.spec), f.spec.doc});
  }
  return rows;
}
const std::vector<std::string> kHeader = {"key", "type", "default", "unit", "range", "description"};
}  // namespace

std::string markdown_table(const std::vector<Field>& fields) {
  std::string s = "|";
  for (const std::string& h : kHeader) s += " " + h + " |";
  s += "\n|";
  for (std::size_t i = 0; i < kHeader.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& row : rows_of(fields)) {
    s += "|";
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::string cell = row[i];
      // Code spans keep keys, types and values literal; a '|' in a cell would end it.
      for (std::size_t p = cell.find('|'); p != std::string::npos; p = cell.find('|', p + 2)) cell.replace(p, 1, "\\|");
      const bool code = i < 3 && !cell.empty();
      s += " " + (code ? "`" + cell + "`" : cell) + " |";
    }
    s += "\n";
  }
  return s;
}

std::string text_table(const std::vector<Field>& fields) {
  const auto rows = rows_of(fields);
  std::vector<std::size_t> width(kHeader.size());
  for (std::size_t i = 0; i < kHeader.size(); ++i) width[i] = kHeader[i].size();
  for (const auto& row : rows) {
    for (std::size_t i = 0; i + 1 < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  auto line = [&](const std::vector<std::string>& row) {
    std::string s;
    for (std::size_t i = 0; i < row.size(); ++i) {
      s += row[i];
      if (i + 1 < row.size()) s += std::string(width[i] - row[i].size() + 2, ' ');
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s + "\n";
  };
  std::string s = line(kHeader);
  for (const auto& row : rows) s += line(row);
  return s;
}

}  // namespace tabv::config
