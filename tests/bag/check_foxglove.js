// An independent check of the Foxglove channels of a tabv MCAP file: reads FILE with @mcap/core and
// validates every message of every channel whose schema is foxglove.<Name> against Foxglove's own
// JSON Schema of <Name> (the @foxglove/schemas npm package, compiled with ajv; both installed by
// tools/setup.sh into build/npm). Prints one JSON object, per topic: the schema name, the message
// count, the count that failed validation and the first failure.
//   node check_foxglove.js NODE_MODULES_DIR FILE
// Exit 0 with the JSON on stdout; exit 1 with the error on stderr.
"use strict";
const fs = require("fs");
const path = require("path");
const { readableFile } = require("./readable_file");

async function main() {
  const [modules, file] = process.argv.slice(2);
  const { McapIndexedReader } = require(path.resolve(modules, "@mcap/core"));
  const official = require(path.resolve(modules, "@foxglove/schemas/jsonschema"));
  const Ajv = require(path.resolve(modules, "ajv"));
  // Not strict: Foxglove's schemas carry annotations (contentEncoding, $comment) ajv does not know.
  const ajv = new Ajv({ strict: false, allErrors: false });
  const { fd, readable } = readableFile(file);
  const reader = await McapIndexedReader.Initialize({ readable });
  const validators = new Map();  // channel id -> { topic, schema, validate }
  const out = {};
  for (const c of reader.channelsById.values()) {
    const s = reader.schemasById.get(c.schemaId);
    if (!s || !s.name.startsWith("foxglove.")) continue;
    const name = s.name.slice("foxglove.".length);
    if (!official[name]) throw new Error(`${c.topic}: ${s.name} is no schema of @foxglove/schemas`);
    validators.set(c.id, { topic: c.topic, validate: ajv.compile(official[name]) });
    out[c.topic] = { schema: s.name, messages: 0, invalid: 0, first_error: null };
  }
  for await (const m of reader.readMessages()) {
    const v = validators.get(m.channelId);
    if (!v) continue;
    const o = out[v.topic];
    ++o.messages;
    const value = JSON.parse(new TextDecoder().decode(m.data));
    if (!v.validate(value)) {
      ++o.invalid;
      if (o.first_error === null) o.first_error = ajv.errorsText(v.validate.errors);
    }
  }
  fs.closeSync(fd);
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stderr.write(String(e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
