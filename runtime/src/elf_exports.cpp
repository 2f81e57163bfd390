#include "elf_exports.hpp"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "tabv/runtime/error.hpp"

namespace tabv::detail {

namespace {
// Reads `size` bytes at `offset` of the file; throws if the file is shorter.
std::vector<char> read_at(std::ifstream& in, uint64_t file_size, uint64_t offset, uint64_t size,
                          const std::string& path) {
  if (offset > file_size || size > file_size - offset) {
    throw Error("'" + path + "' is not a valid ELF file (a table lies past its end)");
  }
  std::vector<char> bytes(size);
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) throw Error("cannot read '" + path + "'");
  return bytes;
}

template <class T>
T at(const std::vector<char>& bytes, uint64_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}
}  // namespace

ElfExports::ElfExports(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot open '" + path + "'");
  const auto file_size = static_cast<uint64_t>(in.tellg());
  const std::string not_elf = "'" + path + "' is not a 64-bit ELF shared library of this machine";
  if (file_size < sizeof(Elf64_Ehdr)) throw Error(not_elf);
  const std::vector<char> header = read_at(in, file_size, 0, sizeof(Elf64_Ehdr), path);
  const auto eh = at<Elf64_Ehdr>(header, 0);
  const bool little_endian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64 ||
      eh.e_ident[EI_DATA] != (little_endian ? ELFDATA2LSB : ELFDATA2MSB) || eh.e_type != ET_DYN ||
      eh.e_shentsize != sizeof(Elf64_Shdr)) {
    throw Error(not_elf);
  }
  const std::vector<char> table =
      read_at(in, file_size, eh.e_shoff, static_cast<uint64_t>(eh.e_shnum) * sizeof(Elf64_Shdr), path);
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  for (uint16_t i = 0; i < eh.e_shnum; ++i) sections[i] = at<Elf64_Shdr>(table, i * sizeof(Elf64_Shdr));
  for (const Elf64_Shdr& dynsym : sections) {
    if (dynsym.sh_type != SHT_DYNSYM || dynsym.sh_link >= sections.size()) continue;
    const Elf64_Shdr& strtab = sections[dynsym.sh_link];
    const std::vector<char> syms = read_at(in, file_size, dynsym.sh_offset, dynsym.sh_size, path);
    const std::vector<char> names = read_at(in, file_size, strtab.sh_offset, strtab.sh_size, path);
    for (uint64_t off = 0; off + sizeof(Elf64_Sym) <= syms.size(); off += sizeof(Elf64_Sym)) {
      const auto sym = at<Elf64_Sym>(syms, off);
      const unsigned bind = ELF64_ST_BIND(sym.st_info);
      const unsigned type = ELF64_ST_TYPE(sym.st_info);
      if (sym.st_shndx == SHN_UNDEF || sym.st_shndx >= sections.size() || (bind != STB_GLOBAL && bind != STB_WEAK) ||
          ELF64_ST_VISIBILITY(sym.st_other) != STV_DEFAULT || sym.st_name >= names.size()) {
        continue;
      }
      const char* name = names.data() + sym.st_name;
      if (std::memchr(name, '\0', names.size() - sym.st_name) == nullptr) continue;
      Symbol s;
      s.size = sym.st_size;
      s.object = type == STT_OBJECT;
      const Elf64_Shdr& section = sections[sym.st_shndx];
      if (s.object && s.size == 4 && section.sh_type == SHT_PROGBITS && sym.st_value >= section.sh_addr &&
          sym.st_value - section.sh_addr + 4 <= section.sh_size) {
        const std::vector<char> bytes =
            read_at(in, file_size, section.sh_offset + (sym.st_value - section.sh_addr), 4, path);
        s.value = at<uint32_t>(bytes, 0);
      }
      symbols_[name] = s;
    }
  }
}

bool ElfExports::has(const std::string& name) const { return symbols_.count(name) != 0; }

std::optional<uint32_t> ElfExports::u32(const std::string& name) const {
  auto it = symbols_.find(name);
  return it == symbols_.end() ? std::nullopt : it->second.value;
}

}  // namespace tabv::detail
