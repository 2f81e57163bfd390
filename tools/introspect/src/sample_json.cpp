#include "tabv/introspect/sample_json.hpp"

#include <dds/dds.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "base64.hpp"
#include "json_floating.hpp"
#include "tabv/runtime/error.hpp"
#include "type_tree.hpp"

namespace tabv::introspect {

namespace {

using Node = SamplePrinter::Node;

template <class T>
void store(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

bool is_bytes(const Node& n) {
  return (n.kind == Kind::kSequence || n.kind == Kind::kArray) && n.element->kind == Kind::kUInt8;
}

// ---- sample -> JSON ---------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}

  void object(const Node& s, const uint8_t* base) {
    out_ += '{';
    bool first = true;
    for (const Node::Member& m : s.members) {
      const uint8_t* p = base + m.offset;
      if (m.external) {
        const void* ptr = load<const void*>(p);
        if (ptr == nullptr) continue;  // an absent @optional member
        p = static_cast<const uint8_t*>(ptr);
      } else if (m.type->kind == Kind::kString && load<const char*>(p) == nullptr) {
        continue;  // an absent @optional string
      }
      if (!first) out_ += ',';
      first = false;
      string(m.name.data(), m.name.size());
      out_ += ':';
      value(*m.type, p);
    }
    out_ += '}';
  }

 private:
  void value(const Node& n, const uint8_t* p) {
    switch (n.kind) {
      case Kind::kStruct:
        object(n, p);
        return;
      case Kind::kSequence:
      case Kind::kArray: {
        const uint8_t* data = p;
        std::size_t count = n.length;
        if (n.kind == Kind::kSequence) {
          const auto seq = load<dds_sequence_t>(p);
          data = seq._buffer;
          count = seq._buffer == nullptr ? 0 : seq._length;
        }
        if (is_bytes(n)) {
          out_ += '"';
          append_base64(data, count, out_);
          out_ += '"';
          return;
        }
        out_ += '[';
        for (std::size_t k = 0; k < count; ++k) {
          if (k != 0) out_ += ',';
          value(*n.element, data + k * n.element->size);
        }
        out_ += ']';
        return;
      }
      case Kind::kBool:
        out_ += load<bool>(p) ? "true" : "false";
        return;
      case Kind::kInt8:
      case Kind::kInt16:
      case Kind::kInt32:
      case Kind::kInt64:
        number(load_signed(p, n.size));
        return;
      case Kind::kUInt8:
      case Kind::kUInt16:
      case Kind::kUInt32:
      case Kind::kUInt64:
        number(load_unsigned(p, n.size));
        return;
      case Kind::kFloat32:
        floating(load<float>(p));
        return;
      case Kind::kFloat64:
        floating(load<double>(p));
        return;
      case Kind::kString: {
        const char* s = load<const char*>(p);
        string(s, s == nullptr ? 0 : std::strlen(s));
        return;
      }
      case Kind::kBoundedString: {
        const char* s = reinterpret_cast<const char*>(p);
        std::size_t len = 0;
        while (len < n.size && s[len] != '\0') ++len;
        string(s, len);
        return;
      }
      case Kind::kEnum: {
        const int64_t v = load_signed(p, n.size);
        for (const auto& [literal, name] : n.literals) {
          if (literal == v) {
            string(name.data(), name.size());
            return;
          }
        }
        number(v);
        return;
      }
      case Kind::kBitmask:
        number(load_unsigned(p, n.size));
        return;
    }
  }

  template <class T>
  void number(T v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
  }

  template <class T>
  void floating(T v) {
    if (std::isnan(v)) {
      out_ += "\"NaN\"";
    } else if (std::isinf(v)) {
      out_ += v < 0 ? "\"-Infinity\"" : "\"Infinity\"";
    } else {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
      out_.append(buf, r.ptr);
    }
  }

  void string(const char* s, std::size_t len) {
    static constexpr char kHex[] = "0123456789abcdef";
    out_ += '"';
    for (std::size_t i = 0; i < len; ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\r':
          out_ += "\\r";
          break;
        case '\t':
          out_ += "\\t";
          break;
        default:
          if (c < 0x20) {
            out_ += "\\u00";
            out_ += kHex[c >> 4];
            out_ += kHex[c & 15];
          } else {
            out_ += static_cast<char>(c);
          }
      }
    }
    out_ += '"';
  }

  std::string& out_;
};

// ---- JSON Schema ------------------------------------------------------------------------------

template <class T>
void integer_range(nlohmann::json& j) {
  j["minimum"] = std::numeric_limits<T>::min();
  j["maximum"] = std::numeric_limits<T>::max();
}

nlohmann::json schema_of(const Node& n) {
  nlohmann::json j = nlohmann::json::object();
  switch (n.kind) {
    case Kind::kStruct: {
      j["type"] = "object";
      j["properties"] = nlohmann::json::object();
      nlohmann::json required = nlohmann::json::array();
      for (const Node::Member& m : n.members) {
        j["properties"][m.name] = schema_of(*m.type);
        if (!m.external) required.push_back(m.name);
      }
      j["required"] = required;
      j["additionalProperties"] = false;
      break;
    }
    case Kind::kSequence:
    case Kind::kArray:
      if (is_bytes(n)) {
        j["type"] = "string";
        j["contentEncoding"] = "base64";
        j["description"] = n.kind == Kind::kArray ? "uint8[" + std::to_string(n.length) + "] as base64"
                                                  : std::string("sequence<uint8> as base64");
      } else {
        j["type"] = "array";
        j["items"] = schema_of(*n.element);
        if (n.kind == Kind::kArray) {
          j["minItems"] = n.length;
          j["maxItems"] = n.length;
        }
      }
      break;
    case Kind::kBool:
      j["type"] = "boolean";
      break;
    case Kind::kInt8:
    case Kind::kUInt8:
    case Kind::kInt16:
    case Kind::kUInt16:
    case Kind::kInt32:
    case Kind::kUInt32:
    case Kind::kInt64:
    case Kind::kUInt64:
      j["type"] = "integer";
      j["description"] = idl_name(n.kind);
      switch (n.kind) {
        case Kind::kInt8:
          integer_range<int8_t>(j);
          break;
        case Kind::kUInt8:
          integer_range<uint8_t>(j);
          break;
        case Kind::kInt16:
          integer_range<int16_t>(j);
          break;
        case Kind::kUInt16:
          integer_range<uint16_t>(j);
          break;
        case Kind::kInt32:
          integer_range<int32_t>(j);
          break;
        case Kind::kUInt32:
          integer_range<uint32_t>(j);
          break;
        case Kind::kUInt64:
          j["minimum"] = 0;
          break;
        default:
          break;
      }
      break;
    case Kind::kFloat32:
    case Kind::kFloat64:
      // Foxglove reads one "type" per field: non-finite values, written as the strings "NaN",
      // "Infinity" and "-Infinity", are said in the description rather than in a type list.
      j["type"] = "number";
      j["description"] = std::string(idl_name(n.kind)) + "; NaN, Infinity, -Infinity as strings";
      break;
    case Kind::kString:
      j["type"] = "string";
      break;
    case Kind::kBoundedString:
      j["type"] = "string";
      j["maxLength"] = n.size - 1;
      break;
    case Kind::kEnum: {
      j["type"] = "string";
      nlohmann::json names = nlohmann::json::array();
      for (const auto& [value, name] : n.literals) names.push_back(name);
      j["enum"] = names;
      break;
    }
    case Kind::kBitmask: {
      j["type"] = "integer";
      j["minimum"] = 0;
      std::string d = "bitmask:";
      for (const auto& [position, name] : n.literals) d += " " + name + " = 1 << " + std::to_string(position);
      j["description"] = d;
      break;
    }
  }
  return j;
}

// ---- JSON -> sample ---------------------------------------------------------------------------

class Reader {
 public:
  void object(const Node& s, const nlohmann::json& j, uint8_t* base, const std::string& path) {
    if (!j.is_object()) fail(path, "an object");
    for (const auto& [key, value] : j.items()) {
      bool known = false;
      for (const Node::Member& m : s.members) known = known || m.name == key;
      if (known) continue;
      std::string names;
      for (const Node::Member& m : s.members) names += (names.empty() ? "" : ", ") + m.name;
      throw Error("field '" + (path.empty() ? key : path + "." + key) + "': no such member (members" +
                  (path.empty() ? std::string() : " of '" + path + "'") + ": " + names + ")");
    }
    for (const Node::Member& m : s.members) {
      const auto it = j.find(m.name);
      if (it == j.end() || it->is_null()) continue;
      const std::string sub = path.empty() ? m.name : path + "." + m.name;
      uint8_t* p = base + m.offset;
      if (m.external) {
        void* ptr = dds_alloc(m.type->size);
        store<void*>(p, ptr);
        p = static_cast<uint8_t*>(ptr);
      }
      value(*m.type, *it, p, sub);
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& path, const std::string& expected) {
    throw Error("field '" + (path.empty() ? std::string("(message)") : path) + "': expected " + expected);
  }

  void value(const Node& n, const nlohmann::json& j, uint8_t* p, const std::string& path) {
    switch (n.kind) {
      case Kind::kStruct:
        object(n, j, p, path);
        return;
      case Kind::kSequence:
      case Kind::kArray:
        collection(n, j, p, path);
        return;
      case Kind::kBool:
        if (!j.is_boolean()) fail(path, "true or false");
        store<bool>(p, j.get<bool>());
        return;
      case Kind::kInt8:
        return integer<int8_t>(j, p, path);
      case Kind::kUInt8:
        return integer<uint8_t>(j, p, path);
      case Kind::kInt16:
        return integer<int16_t>(j, p, path);
      case Kind::kUInt16:
        return integer<uint16_t>(j, p, path);
      case Kind::kInt32:
        return integer<int32_t>(j, p, path);
      case Kind::kUInt32:
        return integer<uint32_t>(j, p, path);
      case Kind::kInt64:
        return integer<int64_t>(j, p, path);
      case Kind::kUInt64:
        return integer<uint64_t>(j, p, path);
      case Kind::kBitmask:
        if (n.size == 1) return integer<uint8_t>(j, p, path);
        if (n.size == 2) return integer<uint16_t>(j, p, path);
        if (n.size == 4) return integer<uint32_t>(j, p, path);
        return integer<uint64_t>(j, p, path);
      case Kind::kFloat32:
        store<float>(p, static_cast<float>(floating(j, path)));
        return;
      case Kind::kFloat64:
        store<double>(p, floating(j, path));
        return;
      case Kind::kString: {
        if (!j.is_string()) fail(path, "a string");
        store<char*>(p, dds_string_dup(j.get_ref<const std::string&>().c_str()));
        return;
      }
      case Kind::kBoundedString: {
        if (!j.is_string()) fail(path, "a string");
        const std::string& s = j.get_ref<const std::string&>();
        if (s.size() + 1 > n.size) fail(path, "a string of at most " + std::to_string(n.size - 1) + " bytes");
        std::memcpy(p, s.c_str(), s.size() + 1);
        return;
      }
      case Kind::kEnum: {
        int64_t v = 0;
        if (j.is_string()) {
          bool found = false;
          for (const auto& [literal, name] : n.literals) {
            if (name == j.get_ref<const std::string&>()) {
              v = literal;
              found = true;
            }
          }
          if (!found) fail(path, "one of the enum's names (not '" + j.get<std::string>() + "')");
        } else if (j.is_number_integer()) {
          v = j.get<int64_t>();
        } else {
          fail(path, "an enum name");
        }
        if (n.size == 1) store<int8_t>(p, static_cast<int8_t>(v));
        if (n.size == 2) store<int16_t>(p, static_cast<int16_t>(v));
        if (n.size == 4) store<int32_t>(p, static_cast<int32_t>(v));
        if (n.size == 8) store<int64_t>(p, v);
        return;
      }
    }
  }

  void collection(const Node& n, const nlohmann::json& j, uint8_t* p, const std::string& path) {
    const Node& e = *n.element;
    std::vector<uint8_t> bytes;
    std::size_t count = 0;
    if (is_bytes(n)) {
      if (!j.is_string()) fail(path, "a base64 string");
      auto decoded = from_base64(j.get_ref<const std::string&>());
      if (!decoded) fail(path, "a base64 string");
      bytes = std::move(*decoded);
      count = bytes.size();
    } else {
      if (!j.is_array()) fail(path, "an array");
      count = j.size();
    }
    uint8_t* data = p;
    if (n.kind == Kind::kArray) {
      if (count != n.length) fail(path, std::to_string(n.length) + " elements, not " + std::to_string(count));
    } else {
      dds_sequence_t seq{};
      if (count != 0) {
        seq._buffer = static_cast<uint8_t*>(dds_alloc(count * e.size));
        seq._maximum = seq._length = static_cast<uint32_t>(count);
        seq._release = true;
      }
      store(p, seq);
      data = seq._buffer;
    }
    if (!bytes.empty()) {
      std::memcpy(data, bytes.data(), bytes.size());
      return;
    }
    for (std::size_t k = 0; k < count; ++k) {  // (bytes returned above, or count is 0)
      value(e, j[k], data + k * e.size, path + "[" + std::to_string(k) + "]");
    }
  }

  template <class T>
  static void integer(const nlohmann::json& j, uint8_t* p, const std::string& path) {
    const std::string range = "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                              std::to_string(std::numeric_limits<T>::max()) + "]";
    if (j.is_number_unsigned()) {
      const auto v = j.get<uint64_t>();
      if (v > static_cast<uint64_t>(std::numeric_limits<T>::max())) fail(path, range);
      store<T>(p, static_cast<T>(v));
    } else if (j.is_number_integer()) {
      const auto v = j.get<int64_t>();
      if constexpr (std::is_unsigned_v<T>) {
        if (v < 0) fail(path, range);
        if (static_cast<uint64_t>(v) > static_cast<uint64_t>(std::numeric_limits<T>::max())) fail(path, range);
      } else {
        if (v < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
            v > static_cast<int64_t>(std::numeric_limits<T>::max())) {
          fail(path, range);
        }
      }
      store<T>(p, static_cast<T>(v));
    } else {
      fail(path, range);
    }
  }

  static double floating(const nlohmann::json& j, const std::string& path) {
    if (const std::optional<double> v = json_floating(j)) return *v;
    fail(path, "a number (or \"NaN\", \"Infinity\", \"-Infinity\")");
  }
};

}  // namespace

void append_json(const SamplePrinter& type, const void* sample, std::string& out) {
  Writer(out).object(type.type_tree(), static_cast<const uint8_t*>(sample));
}

std::string json_schema(const SamplePrinter& type) {
  nlohmann::json j = schema_of(type.type_tree());
  nlohmann::json schema = nlohmann::json::object();
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = type.type_name();
  for (auto& [key, value] : j.items()) schema[key] = value;
  return schema.dump();
}

void sample_from_json(const SamplePrinter& type, const nlohmann::json& json, void* sample) {
  Reader().object(type.type_tree(), json, static_cast<uint8_t*>(sample), "");
}

}  // namespace tabv::introspect
