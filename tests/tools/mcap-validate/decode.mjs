#!/usr/bin/env node
// Decodes every message of an MCAP file the way Foxglove does, with Foxglove's own OMG IDL
// libraries (not ours; foxglove_reader.mjs). Prints one JSON
// line per topic: {"topic","schema","messages","decoded","failed","first_error",
// "frames":[first,last] (frame streams: header.frame_index), "lengths":{field: total}} (the
// summed lengths of the message's top-level sequences and strings, to compare with what was
// published), then {"file","messages","failed"}. Exits 1 when a schema does not parse or a
// message does not decode.
//
// usage: node decode.mjs FILE
import { forEachDecoded } from "./foxglove_reader.mjs";

function summariseInto(topic, message) {
  const index = message?.header?.frame_index;
  if (index !== undefined) {
    const f = BigInt(index);
    topic.frames = topic.frames ? [f < topic.frames[0] ? f : topic.frames[0], f > topic.frames[1] ? f : topic.frames[1]] : [f, f];
  }
  for (const [field, value] of Object.entries(message ?? {})) {
    if (Array.isArray(value) || ArrayBuffer.isView(value) || typeof value === "string") {
      topic.lengths[field] = (topic.lengths[field] ?? 0) + value.length;
    }
  }
}

async function main() {
  const file = process.argv[2];
  if (!file) {
    console.error("usage: node decode.mjs FILE");
    process.exit(2);
  }
  const topics = new Map();
  let messages = 0;
  let failed = 0;
  await forEachDecoded(file, ({ topic, schema, message, error }) => {
    let t = topics.get(topic);
    if (!t) {
      t = { topic, schema, messages: 0, decoded: 0, failed: 0, lengths: {} };
      topics.set(topic, t);
    }
    ++t.messages;
    ++messages;
    if (error === undefined) {
      summariseInto(t, message);
      ++t.decoded;
    } else {
      ++t.failed;
      ++failed;
      t.first_error ??= error;
    }
  });
  const json = (v) => JSON.stringify(v, (_, x) => (typeof x === "bigint" ? Number(x) : x));
  for (const t of topics.values()) console.log(json(t));
  console.log(json({ file, messages, failed }));
  process.exit(failed > 0 ? 1 : 0);
}

main().catch((e) => {
  console.error(`decode.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
