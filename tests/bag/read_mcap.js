// An independent check of tabv's MCAP files: reads FILE with @mcap/core's McapIndexedReader (the
// reference TypeScript implementation, installed by tools/setup.sh into build/npm) and prints one
// JSON object: the magic, header, schemas, channels, statistics, chunk indexes, and every message
// (its JSON text, checked to parse) with its times, for test_bag.cpp to compare with what was published.
//   node read_mcap.js NODE_MODULES_DIR FILE
// Exit 0 with the JSON on stdout; exit 1 with the reader's error on stderr.
"use strict";
const fs = require("fs");
const path = require("path");
const { readableFile } = require("./readable_file");

async function main() {
  const [modules, file] = process.argv.slice(2);
  const { McapIndexedReader } = require(path.resolve(modules, "@mcap/core"));
  const { fd, size, readable } = readableFile(file);
  const head = Buffer.alloc(8);
  fs.readSync(fd, head, 0, 8, 0);
  const tail = Buffer.alloc(8);
  fs.readSync(fd, tail, 0, 8, Number(size) - 8);
  const reader = await McapIndexedReader.Initialize({ readable });
  const out = {
    magic: head.toString("latin1") === "\x89MCAP0\r\n" && tail.equals(head),
    header: { profile: reader.header.profile, library: reader.header.library },
    schemas: [],
    channels: [],
    statistics: null,
    chunkIndexes: reader.chunkIndexes.length,
    messageIndexOffsets: reader.chunkIndexes.reduce((n, c) => n + c.messageIndexOffsets.size, 0),
    messages: [],
  };
  for (const s of reader.schemasById.values()) {
    out.schemas.push({
      id: s.id,
      name: s.name,
      encoding: s.encoding,
      data: JSON.parse(new TextDecoder().decode(s.data)),
    });
  }
  const topicOf = new Map();
  for (const c of reader.channelsById.values()) {
    topicOf.set(c.id, c.topic);
    out.channels.push({
      id: c.id,
      schemaId: c.schemaId,
      topic: c.topic,
      messageEncoding: c.messageEncoding,
      metadata: Object.fromEntries(c.metadata),
    });
  }
  const st = reader.statistics;
  if (st) {
    const counts = {};
    for (const [id, n] of st.channelMessageCounts) counts[id] = Number(n);
    out.statistics = {
      messageCount: Number(st.messageCount),
      schemaCount: st.schemaCount,
      channelCount: st.channelCount,
      chunkCount: st.chunkCount,
      channelMessageCounts: counts,
    };
  }
  // readMessages goes through the chunk indexes and message indexes, and checks the chunks' CRCs.
  // Each message is parsed here (valid JSON for JavaScript) and passed on as its text too: JSON.parse
  // rounds 64-bit integers (nanosecond stamps) to doubles, the C++ test reads the text exactly.
  for await (const m of reader.readMessages()) {
    const text = new TextDecoder("utf-8", { fatal: true }).decode(m.data);
    JSON.parse(text);
    out.messages.push({
      topic: topicOf.get(m.channelId),
      sequence: m.sequence,
      logTime: m.logTime.toString(),
      publishTime: m.publishTime.toString(),
      text,
    });
  }
  fs.closeSync(fd);
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stderr.write(`read_mcap.js: ${e && e.message ? e.message : e}\n`);
  process.exit(1);
});
