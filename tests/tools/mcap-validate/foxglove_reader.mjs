// Messages of an MCAP file decoded the way Foxglove decodes them, with Foxglove's own OMG IDL
// libraries: each channel's schema (encoding "omgidl") parsed by @foxglove/omgidl-parser's
// parseIDL, each message (encoding "cdr") read by @foxglove/omgidl-serialization's
// MessageReader for the schema's root type. Shared by decode.mjs and scene_counts.mjs.
import { McapIndexedReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { open } from "node:fs/promises";
import { FileReadable, decompressHandlers } from "./mcap_file.mjs";

// The reader of one schema; throws the reason there is none.
export function readerFor(schema) {
  if (schema.encoding !== "omgidl") throw new Error(`schema encoding '${schema.encoding}', not omgidl`);
  const text = new TextDecoder().decode(schema.data);
  return new MessageReader(schema.name, parseIDL(text));
}

// Calls visit({topic, schema, logTime, message, error}) for every message of `file` in log-time
// order; `message` is the decoded value, or undefined with `error` set when it did not decode.
export async function forEachDecoded(file, visit) {
  const handle = await open(file, "r");
  try {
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
    for await (const m of reader.readMessages()) {
      const channel = reader.channelsById.get(m.channelId);
      const schema = reader.schemasById.get(channel.schemaId)?.name ?? "";
      const r = readers.get(channel.schemaId);
      let message, error;
      try {
        if (r instanceof Error || r === undefined) throw r ?? new Error("no schema");
        message = r.readMessage(m.data);
      } catch (e) {
        error = `message at log time ${m.logTime}: ${e.message}`;
      }
      visit({ topic: channel.topic, schema, logTime: m.logTime, message, error });
    }
  } finally {
    await handle.close();
  }
}
