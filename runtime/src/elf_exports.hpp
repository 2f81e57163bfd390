#pragma once
// Internal: what a shared library file exports, read from its ELF dynamic symbol table without
// loading it, so that the graph loader can refuse a file before dlopen runs any of its code.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace tabv::detail {

class ElfExports {
 public:
  /// Reads the exported (defined, global or weak) symbols of `path`. Throws tabv::Error when the
  /// file cannot be read or is not an ELF64 shared object in this machine's byte order.
  explicit ElfExports(const std::string& path);

  /// True when the library defines and exports `name`.
  bool has(const std::string& name) const;
  /// The value of the exported 4-byte object `name` as stored in the file (it must need no
  /// relocation: an integer constant); nullopt when `name` is not such an object.
  std::optional<uint32_t> u32(const std::string& name) const;

 private:
  struct Symbol {
    uint64_t size = 0;
    bool object = false;
    std::optional<uint32_t> value;  ///< objects of 4 bytes in a PROGBITS section
  };
  std::map<std::string, Symbol> symbols_;
};

}  // namespace tabv::detail
