#pragma once
// The type tree of SamplePrinter (sample_printer.hpp), shared by the files that walk samples with
// it: sample_printer.cpp (builds it, prints YAML) and sample_json.cpp (JSON, JSON Schema).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tabv/introspect/sample_printer.hpp"

namespace tabv::introspect {

enum class Kind {
  kBool,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64,
  kString,         // char* (may be null for an absent @optional string)
  kBoundedString,  // char[size], NUL-terminated
  kEnum,
  kBitmask,
  kStruct,
  kSequence,  // dds_sequence_t {_maximum, _length, _buffer, _release}
  kArray,     // `length` elements inline
};

struct SamplePrinter::Node {
  Kind kind = Kind::kStruct;
  /// Bytes one value occupies in memory: the element stride when it is an element of a collection.
  std::size_t size = 0;
  /// True for values printed on one line: scalars and collections of inline values.
  bool is_inline = false;
  /// Struct, enum, bitmask: the qualified type name ("tabv::msgs::Header"); else empty.
  std::string type_name;
  /// Struct: "final", "appendable" or "mutable".
  std::string extensibility;
  /// Enum: literal value -> name. Bitmask: bit position -> flag name.
  std::vector<std::pair<int64_t, std::string>> literals;
  struct Member {
    std::string name;
    std::size_t offset = 0;
    /// The member is stored as a pointer (@optional or @external); null means absent.
    bool external = false;
    std::shared_ptr<const Node> type;
  };
  std::vector<Member> members;          // kStruct
  std::shared_ptr<const Node> element;  // kSequence, kArray
  std::size_t length = 0;               // kArray: number of elements (multi-dimensional: flattened)
  std::vector<std::size_t> dims;        // kArray: its dimensions as declared ([2][3] -> {2, 3}); product = length
};

/// The IDL name of a primitive or string kind ("int16", "double", "string"); "" for the others.
inline const char* idl_name(Kind k) {
  switch (k) {
    case Kind::kBool:
      return "boolean";
    case Kind::kInt8:
      return "int8";
    case Kind::kUInt8:
      return "uint8";
    case Kind::kInt16:
      return "int16";
    case Kind::kUInt16:
      return "uint16";
    case Kind::kInt32:
      return "int32";
    case Kind::kUInt32:
      return "uint32";
    case Kind::kInt64:
      return "int64";
    case Kind::kUInt64:
      return "uint64";
    case Kind::kFloat32:
      return "float";
    case Kind::kFloat64:
      return "double";
    case Kind::kString:
      return "string";
    default:
      return "";
  }
}

/// Where the value `field` names is in the sample at `base`: null when the sample has none (a
/// sequence shorter than an index, an absent @optional member).
const uint8_t* locate(const SamplePrinter::Node& root, const FieldPath& field, const uint8_t* base);

/// A value of type T at p (any alignment).
template <class T>
T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// A signed or unsigned integer of `size` bytes (1, 2, 4, else 8) at p.
inline int64_t load_signed(const uint8_t* p, std::size_t size) {
  switch (size) {
    case 1:
      return load<int8_t>(p);
    case 2:
      return load<int16_t>(p);
    case 4:
      return load<int32_t>(p);
    default:
      return load<int64_t>(p);
  }
}
inline uint64_t load_unsigned(const uint8_t* p, std::size_t size) {
  switch (size) {
    case 1:
      return load<uint8_t>(p);
    case 2:
      return load<uint16_t>(p);
    case 4:
      return load<uint32_t>(p);
    default:
      return load<uint64_t>(p);
  }
}

}  // namespace tabv::introspect
