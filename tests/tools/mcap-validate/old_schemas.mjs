#!/usr/bin/env node
// Writes a copy of an MCAP recording whose schemas have include guards around them, as
// msk-bag wrote them before the schemas were made self-contained: the recordings that
// Foxglove refuses and `msk-bag filter` must repair. Written with @mcap/core's McapWriter
// (not ours); channels, metadata and messages are copied as they are.
//
// usage: node old_schemas.mjs IN OUT
import { McapIndexedReader, McapWriter } from "@mcap/core";
import { open } from "node:fs/promises";
import { FileReadable, decompressHandlers } from "./mcap_file.mjs";

class FileWritable {
  constructor(handle) {
    this.handle = handle;
    this.offset = 0n;
  }
  position() {
    return this.offset;
  }
  async write(buffer) {
    await this.handle.write(buffer);
    this.offset += BigInt(buffer.length);
  }
}

function guarded(name, data) {
  const guard = `MSK_${name.replace(/\W/g, "_").toUpperCase()}_IDL`;
  const text = `#ifndef ${guard}\n#define ${guard}\n${new TextDecoder().decode(data)}#endif\n`;
  return new TextEncoder().encode(text);
}

async function main() {
  const [input, output] = process.argv.slice(2);
  if (!input || !output) {
    console.error("usage: node old_schemas.mjs IN OUT");
    process.exit(2);
  }
  const inHandle = await open(input, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileReadable(inHandle, (await inHandle.stat()).size),
    decompressHandlers,
  });
  const outHandle = await open(output, "w");
  const writer = new McapWriter({ writable: new FileWritable(outHandle) });
  await writer.start({ profile: reader.header.profile, library: "old_schemas.mjs" });
  const schemaIds = new Map();
  for (const [id, s] of reader.schemasById) {
    schemaIds.set(id, await writer.registerSchema({ name: s.name, encoding: s.encoding, data: guarded(s.name, s.data) }));
  }
  const channelIds = new Map();
  for (const [id, c] of reader.channelsById) {
    channelIds.set(
      id,
      await writer.registerChannel({
        topic: c.topic,
        messageEncoding: c.messageEncoding,
        schemaId: schemaIds.get(c.schemaId) ?? 0,
        metadata: c.metadata,
      }),
    );
  }
  let n = 0;
  for await (const m of reader.readMessages()) {
    await writer.addMessage({ ...m, channelId: channelIds.get(m.channelId) });
    ++n;
  }
  await writer.end();
  await outHandle.close();
  await inHandle.close();
  console.log(JSON.stringify({ file: output, messages: n, schemas: schemaIds.size }));
}

main().catch((e) => {
  console.error(`old_schemas.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
