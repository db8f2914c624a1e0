#!/usr/bin/env node
// Decodes every message of an MCAP file the way Foxglove does, with Foxglove's own OMG IDL
// libraries (not ours): each channel's schema (encoding "omgidl") parsed by
// @foxglove/omgidl-parser's parseIDL, each message (encoding "cdr") read by
// @foxglove/omgidl-serialization's MessageReader for the schema's root type. Prints one JSON
// line per topic: {"topic","schema","messages","decoded","failed","first_error",
// "frames":[first,last] (frame streams: header.frame_index), "lengths":{field: total}} (the
// summed lengths of the message's top-level sequences and strings, to compare with what was
// published), then {"file","messages","failed"}. Exits 1 when a schema does not parse or a
// message does not decode.
//
// usage: node decode.mjs FILE
import { McapIndexedReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { open } from "node:fs/promises";
import { FileReadable, decompressHandlers } from "./mcap_file.mjs";

// The reader of one schema, or the reason there is none.
function readerFor(schema) {
  if (schema.encoding !== "omgidl") throw new Error(`schema encoding '${schema.encoding}', not omgidl`);
  const text = new TextDecoder().decode(schema.data);
  return new MessageReader(schema.name, parseIDL(text));
}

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
  const handle = await open(file, "r");
  const { size } = await handle.stat();
  const reader = await McapIndexedReader.Initialize({ readable: new FileReadable(handle, size), decompressHandlers });
  const readers = new Map(); // schema id -> MessageReader or Error
  for (const [id, schema] of reader.schemasById) {
    try {
      readers.set(id, readerFor(schema));
    } catch (e) {
      readers.set(id, new Error(`schema ${schema.name}: ${e.message}`));
    }
  }
  const topics = new Map();
  let messages = 0;
  let failed = 0;
  for await (const m of reader.readMessages()) {
    const channel = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    let t = topics.get(channel.topic);
    if (!t) {
      t = { topic: channel.topic, schema: schema?.name ?? "", messages: 0, decoded: 0, failed: 0, lengths: {} };
      topics.set(channel.topic, t);
    }
    ++t.messages;
    ++messages;
    const r = readers.get(channel.schemaId);
    try {
      if (r instanceof Error || r === undefined) throw r ?? new Error("no schema");
      summariseInto(t, r.readMessage(m.data));
      ++t.decoded;
    } catch (e) {
      ++t.failed;
      ++failed;
      t.first_error ??= `message at log time ${m.logTime}: ${e.message}`;
    }
  }
  await handle.close();
  const json = (v) => JSON.stringify(v, (_, x) => (typeof x === "bigint" ? Number(x) : x));
  for (const t of topics.values()) console.log(json(t));
  console.log(json({ file, messages, failed }));
  process.exit(failed > 0 ? 1 : 0);
}

main().catch((e) => {
  console.error(`decode.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
