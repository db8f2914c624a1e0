#!/usr/bin/env node
// Validates an MCAP file with the reference TypeScript implementation (@mcap/core), which is
// not ours: opens it through the footer and summary with McapIndexedReader (summary CRC,
// chunk CRCs, message indexes) and streams it whole with McapStreamReader (chunk CRCs,
// footer and trailing magic). Also checks the Data End record's data section CRC, the
// Statistics record against the messages and metadata found, and that both readers agree.
// Prints one JSON line {"file","messages","per_topic","chunks","indexed"}; exits 1 on any
// error. With --expect JSON, messages, per_topic and chunks must equal the given values.
//
// usage: node validate.mjs FILE [--expect '{"messages":N,"per_topic":{...},"chunks":N}']
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32Final, crc32Init, crc32Update } from "@foxglove/crc";
import { createReadStream } from "node:fs";
import { open } from "node:fs/promises";
import { FileReadable, decompressHandlers } from "./mcap_file.mjs";

const sorted = (counts) => Object.fromEntries(Object.entries(counts).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)));
const count = (counts, key) => {
  counts[key] = (counts[key] ?? 0) + 1;
};

async function indexed(file) {
  const handle = await open(file, "r");
  try {
    const readable = new FileReadable(handle, (await handle.stat()).size);
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    if (reader.footer.summaryCrc === 0) throw new Error("indexed: the footer has no summary CRC");
    const perTopic = {};
    const perChannel = new Map();
    let messages = 0;
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(m.channelId);
      if (!channel) throw new Error(`indexed: message on channel ${m.channelId}, not in the summary`);
      count(perTopic, channel.topic);
      perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0n) + 1n);
      ++messages;
    }
    let metadata = 0;
    for await (const _ of reader.readMetadata()) ++metadata;
    const stats = reader.statistics;
    if (!stats) throw new Error("indexed: no Statistics record");
    const problems = [];
    if (stats.messageCount !== BigInt(messages)) problems.push(`message_count ${stats.messageCount} != ${messages}`);
    if (stats.chunkCount !== reader.chunkIndexes.length) {
      problems.push(`chunk_count ${stats.chunkCount} != ${reader.chunkIndexes.length} chunk indexes`);
    }
    if (stats.metadataCount !== metadata) problems.push(`metadata_count ${stats.metadataCount} != ${metadata}`);
    if (stats.channelCount !== reader.channelsById.size) problems.push(`channel_count ${stats.channelCount}`);
    if (stats.schemaCount !== reader.schemasById.size) problems.push(`schema_count ${stats.schemaCount}`);
    for (const [id, n] of stats.channelMessageCounts) {
      if ((perChannel.get(id) ?? 0n) !== n) problems.push(`channel ${id}: ${n} messages in the statistics`);
    }
    if (problems.length) throw new Error(`indexed: Statistics disagree: ${problems.join("; ")}`);
    if (reader.dataSectionCrc !== undefined) {
      // CRC32 of every byte from the start of the file up to the Data End record.
      let crc = crc32Init();
      const end = Number(reader.dataEndOffset);
      for (let at = 0; at < end; at += 1 << 20) {
        crc = crc32Update(crc, await readable.read(BigInt(at), BigInt(Math.min(1 << 20, end - at))));
      }
      crc = crc32Final(crc);
      if (crc !== reader.dataSectionCrc) {
        throw new Error(`indexed: data section CRC ${crc}, the Data End record says ${reader.dataSectionCrc}`);
      }
    }
    return { messages, perTopic: sorted(perTopic), chunks: reader.chunkIndexes.length };
  } finally {
    await handle.close();
  }
}

async function streamed(file) {
  const reader = new McapStreamReader({ decompressHandlers, includeChunks: true, validateCrcs: true });
  const channels = new Map();
  const perTopic = {};
  let messages = 0;
  let chunks = 0;
  for await (const piece of createReadStream(file, { highWaterMark: 1 << 20 })) {
    reader.append(new Uint8Array(piece.buffer, piece.byteOffset, piece.byteLength));
    for (let record; (record = reader.nextRecord()); ) {
      if (record.type === "Channel") channels.set(record.id, record);
      if (record.type === "Chunk") ++chunks;
      if (record.type === "Message") {
        const channel = channels.get(record.channelId);
        if (!channel) throw new Error(`stream: message on channel ${record.channelId} before its Channel record`);
        count(perTopic, channel.topic);
        ++messages;
      }
    }
  }
  if (!reader.done()) throw new Error("stream: the file ends before the footer and trailing magic");
  return { messages, perTopic: sorted(perTopic), chunks };
}

async function main() {
  const args = process.argv.slice(2);
  const file = args[0];
  const expectAt = args.indexOf("--expect");
  if (!file || file.startsWith("--") || (expectAt >= 0 && !args[expectAt + 1])) {
    console.error("usage: node validate.mjs FILE [--expect JSON] [--allow-unindexed]");
    process.exit(2);
  }
  try {
    // --allow-unindexed: a file whose footer has no summary (a full disk left no room for
    // one) is valid MCAP; it is then checked by the stream reader alone.
    const b = await streamed(file);
    let a = b;
    let isIndexed = true;
    try {
      a = await indexed(file);
    } catch (error) {
      if (!args.includes("--allow-unindexed") || !String(error).includes("not indexed")) throw error;
      isIndexed = false;
    }
    const same = (x, y) => JSON.stringify(x) === JSON.stringify(y);
    if (!same(a, b)) throw new Error(`indexed and streamed readers disagree: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`);
    const result = { file, messages: a.messages, per_topic: a.perTopic, chunks: a.chunks, indexed: isIndexed };
    if (expectAt >= 0) {
      const want = JSON.parse(args[expectAt + 1]);
      const got = { messages: result.messages, per_topic: result.per_topic, chunks: result.chunks };
      const wanted = { messages: want.messages, per_topic: sorted(want.per_topic ?? {}), chunks: want.chunks };
      if (!same(got, wanted)) throw new Error(`expected ${JSON.stringify(wanted)}, found ${JSON.stringify(got)}`);
    }
    console.log(JSON.stringify(result));
  } catch (error) {
    console.error(`validate.mjs: ${file}: ${error instanceof Error ? error.message : String(error)}`);
    process.exit(1);
  }
}

await main();
