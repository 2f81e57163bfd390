// A file as @mcap/core's IReadable (size, read at an offset), for the bag tests' node scripts.
"use strict";
const fs = require("fs");

// Opens `file`; returns { fd, size (BigInt), readable }. The caller closes fd.
function readableFile(file) {
  const fd = fs.openSync(file, "r");
  const size = BigInt(fs.fstatSync(fd).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      fs.readSync(fd, buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
  return { fd, size, readable };
}

module.exports = { readableFile };
