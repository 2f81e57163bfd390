#pragma once
/// Type-agnostic printing of DDS samples in the YAML-like format of `ros2 topic echo`.
///
/// The memory layout of a sample comes from the serializer instructions of its topic descriptor
/// (`desc.m_ops`: member offsets, element sizes and element instructions), the names from the
/// complete XTypes TypeObjects in `desc.type_mapping` (member names, enum and bitmask literals).
/// This works with the descriptors idlc generates and with the ones Cyclone builds at run time from
/// discovered type information (`dds_create_topic_descriptor`), so the `tabv topic echo` tool needs
/// no generated code.
///
/// Output, for a struct with a nested struct, a sequence, a string and an enum:
///   header:
///     stamp_ns: 42
///     frame_id: 'world'
///   samples: [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, ... (20 total)]
///   mode: MODE_AERIAL
///   pieces:
///   - duration_s: 1.0
///     coeffs: ...
/// Supported: final, appendable and mutable structs (with inheritance and optional members),
/// primitives, strings (bounded or not), enums, bitmasks, sequences and arrays of any of these.
/// Multi-dimensional arrays print flattened (row-major; `idl()` shows their dimensions). char and int8 print as numbers
/// (Cyclone 0.10's type information does not tell them apart). Unions and recursive types are not supported (the
/// constructor throws).
#include <dds/dds.h>

#include <cstddef>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace tabv::introspect {

/// How samples are printed.
struct PrintOptions {
  /// Sequences and arrays with more elements print their first `max_elements` elements followed by
  /// `... (N total)`. 0 prints every element.
  std::size_t max_elements = 8;
};

struct FieldPath;

/// Prints samples of one topic type. Built once per type (the type tree is kept, the TypeObjects
/// are not), then used for every sample.
class SamplePrinter {
 public:
  /// Builds the printer for `desc`. Throws tabv::Error naming the type (and member) when the
  /// descriptor carries no XTypes type information or uses a construct the printer cannot print.
  explicit SamplePrinter(const dds_topic_descriptor_t& desc);
  ~SamplePrinter();
  SamplePrinter(SamplePrinter&&) noexcept;
  SamplePrinter& operator=(SamplePrinter&&) noexcept;
  SamplePrinter(const SamplePrinter&) = delete;
  SamplePrinter& operator=(const SamplePrinter&) = delete;

  /// The type name from the descriptor, e.g. "tabv::msgs::Ping".
  const std::string& type_name() const { return type_name_; }

  /// Prints `sample` (laid out in memory as the descriptor says, e.g. a sample returned by
  /// dds_take on a reader of a topic created from that descriptor) as YAML-like lines, without
  /// the `---` separator.
  void print(const void* sample, std::ostream& out, const PrintOptions& options = {}) const;

  /// Same as print(), into a string.
  std::string to_string(const void* sample, const PrintOptions& options = {}) const;

  /// Resolves a member path ("header.stamp_ns", "samples[2]", "pieces[0].coeffs") against the
  /// type, as `tabv topic echo --field` takes it. Throws tabv::Error naming the part of the path
  /// that is no member (and the members there), that indexes what is no sequence or array, or
  /// that is beyond a fixed array's length.
  FieldPath field(const std::string& path) const;

  /// Prints the value at `field` of `sample` as print() prints a sample: a scalar or a list of
  /// scalars on one line, a struct as its members, a list of structs as a block list. Returns
  /// false, printing nothing, when this sample has no such value (a sequence shorter than the
  /// index, an absent @optional member).
  bool print_field(const void* sample, const FieldPath& field, std::ostream& out,
                   const PrintOptions& options = {}) const;

  /// Writes one line of comma-separated values without the newline: every scalar of `sample` (or
  /// of its `field`) in declaration order, sequences and arrays element by element (all of
  /// them), numbers as print() shows them, enums by name, strings as they are (in double quotes
  /// with doubled quotes when they hold a comma, a quote or a line break), an absent @optional
  /// member as an empty value. Returns false, writing nothing, as print_field() does.
  bool print_csv(const void* sample, std::ostream& out, const FieldPath* field = nullptr) const;

  /// The type as IDL text: the structs and enums it uses, each once, before the type itself
  /// (modules written out in the names, "struct tabv::msgs::Header { ... };"). Multi-dimensional
  /// arrays show their declared dimensions ("double grid[2][3];"), char and int8 as int8 (the type
  /// information does not tell them apart).
  std::string idl() const;

  struct Node;  // the type tree, defined in src/type_tree.hpp
  /// The type tree (layout and names) the printer walks; sample_json.hpp walks it too.
  const Node& type_tree() const { return *root_; }

 private:
  std::shared_ptr<const Node> root_;
  std::string type_name_;
};

/// A member path resolved by SamplePrinter::field(); valid while its printer lives.
struct FieldPath {
  struct Step {
    bool is_index = false;
    std::size_t member = 0;  ///< !is_index: the member's number in its struct
    std::size_t index = 0;   ///< is_index: the element's number
  };
  std::string text;  ///< as given
  std::vector<Step> steps;
  const SamplePrinter::Node* node = nullptr;  ///< the type of the value the path names
};

/// Formats a double like Python's repr() (what `ros2 topic echo` shows): shortest text that reads
/// back to the same value, fixed notation with at least one decimal for exponents -4..15
/// ("1.0", "0.001", "123456.5"), scientific otherwise ("1e+20", "1.5e-07"), "nan", "inf", "-inf".
std::string format_double(double value);
/// Same for float: the shortest text that reads back to the same float ("0.1", not 0.10000000149).
std::string format_float(float value);
/// Quotes a string for YAML: single quotes ('it''s'), or double quotes with escapes when it
/// contains control characters ("line\n").
std::string quote_string(const char* text, std::size_t length);

}  // namespace tabv::introspect
