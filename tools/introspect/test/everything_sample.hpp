#pragma once
// A printer_test::Everything sample (printer_types.idl) and the text the printer must produce for
// it, written out by hand. Shared by the printer's unit test (generated descriptor) and the echo
// test (descriptor built by Cyclone at run time from discovered type information).
#include <cstring>

#include "printer_types.h"

namespace tabv::introspect::test {

struct EverythingSample {
  char* names[2] = {const_cast<char*>("ann"), const_cast<char*>("bob")};
  printer_test_Colour hues[2] = {printer_test_GREEN, printer_test_RED};
  int32_t n0[2] = {1, 2};
  int32_t n2[1] = {3};
  dds_sequence_long nested[3] = {};
  int32_t lseq[1] = {7};
  int32_t bounded[4] = {1, 2, 3, 4};
  printer_test_Inner inner_seq[1] = {{9, 'z'}};
  char short_names[2][5] = {"ab", "cd"};
  printer_test_Tagged tagged_seq[1] = {{"a", 0.5}};
  double y = 0.5;
  int32_t maybe_long = 77;
  printer_test_Everything msg{};

  EverythingSample() {
    nested[0]._length = nested[0]._maximum = 2;
    nested[0]._buffer = n0;
    nested[2]._length = nested[2]._maximum = 1;
    nested[2]._buffer = n2;
    msg.flag = true;
    msg.ch = 'x';
    msg.i8 = -5;
    msg.u8 = 200;
    msg.o = 255;
    msg.i16 = -300;
    msg.u16 = 60000;
    msg.i32 = -70000;
    msg.u32 = 4000000000u;
    msg.i64 = -9000000000;
    msg.u64 = 18000000000000000000ull;
    msg.f = 0.1f;
    msg.d = 2.0 / 3.0;
    msg.s = const_cast<char*>("it's");
    std::strcpy(msg.bs, "abc");
    msg.hue = printer_test_BLUE;
    msg.perms = printer_test_READ | printer_test_EXEC;
    const double grid[2][3] = {{1, 2, 3}, {4, 5, 6.5}};
    std::memcpy(msg.grid, grid, sizeof grid);
    msg.inners[0] = {1, 'a'};
    msg.inners[1] = {-2, 'b'};
    msg.names._length = msg.names._maximum = 2;
    msg.names._buffer = names;
    msg.hues._length = msg.hues._maximum = 2;
    msg.hues._buffer = hues;
    msg.nested._length = msg.nested._maximum = 3;
    msg.nested._buffer = nested;
    msg.lseq._length = msg.lseq._maximum = 1;
    msg.lseq._buffer = lseq;
    msg.bounded._length = msg.bounded._maximum = 4;
    msg.bounded._buffer = bounded;
    msg.inner_seq._length = msg.inner_seq._maximum = 1;
    msg.inner_seq._buffer = inner_seq;
    msg.short_names._length = msg.short_names._maximum = 2;
    msg.short_names._buffer = short_names;
    std::strcpy(msg.codes[0], "xy");
    std::strcpy(msg.codes[1], "z");
    std::strcpy(msg.tagged.label, "tag");
    msg.tagged.r = 1.25;
    msg.loose.x = 5;
    msg.loose.y = &y;
    msg.loose.s = const_cast<char*>("l");
    msg.derived.parent.base_id = 10;
    msg.derived.own = 11;
    msg.maybe_inner = nullptr;
    msg.maybe_long = &maybe_long;
    msg.tagged_seq._length = msg.tagged_seq._maximum = 1;
    msg.tagged_seq._buffer = tagged_seq;
  }
  EverythingSample(const EverythingSample&) = delete;
  EverythingSample& operator=(const EverythingSample&) = delete;
};

inline const char* const kEverythingText =
    "flag: true\n"
    "ch: 120\n"  // char prints as its code, like ros2 (0.10 cannot tell char from int8)
    "i8: -5\n"
    "u8: 200\n"
    "o: 255\n"
    "i16: -300\n"
    "u16: 60000\n"
    "i32: -70000\n"
    "u32: 4000000000\n"
    "i64: -9000000000\n"
    "u64: 18000000000000000000\n"
    "f: 0.1\n"
    "d: 0.6666666666666666\n"
    "s: 'it''s'\n"
    "bs: 'abc'\n"
    "hue: BLUE\n"
    "perms: READ | EXEC\n"
    "grid: [1.0, 2.0, 3.0, 4.0, 5.0, 6.5]\n"
    "inners:\n"
    "- a: 1\n"
    "  letter: 97\n"
    "- a: -2\n"
    "  letter: 98\n"
    "names: ['ann', 'bob']\n"
    "hues: [GREEN, RED]\n"
    "nested: [[1, 2], [], [3]]\n"
    "lseq: [7]\n"
    "bounded: [1, 2, 3, 4]\n"
    "inner_seq:\n"
    "- a: 9\n"
    "  letter: 122\n"
    "short_names: ['ab', 'cd']\n"
    "codes: ['xy', 'z']\n"
    "tagged:\n"
    "  label: 'tag'\n"
    "  r: 1.25\n"
    "loose:\n"
    "  x: 5\n"
    "  y: 0.5\n"
    "  s: 'l'\n"
    "derived:\n"
    "  base_id: 10\n"
    "  own: 11\n"
    "maybe_inner: null\n"
    "maybe_long: 77\n"
    "tagged_seq:\n"
    "- label: 'a'\n"
    "  r: 0.5\n";

}  // namespace tabv::introspect::test
