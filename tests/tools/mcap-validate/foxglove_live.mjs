#!/usr/bin/env node
// A Foxglove client of a running msk-viewer, made of Foxglove's own libraries: the
// @foxglove/ws-protocol client (subprotocol foxglove.websocket.v1, over the `ws` WebSocket)
// subscribes to channels, and each message is decoded with the channel's omgidl schema by
// @foxglove/omgidl-parser + @foxglove/omgidl-serialization, as Foxglove does. Prints one JSON
// line: the server's name, the channels advertised, per subscribed topic the messages,
// decoded and failed, the frame indices seen (first, last, jumps), the scene's entity kinds,
// and the latency from each sample's source stamp to its arrival here (median, p99, ms).
//
// usage: node foxglove_live.mjs URL --topics T1,T2 [--messages N] [--seconds S] [--pause-s P]
//   --messages N  stop once N messages of the last topic have arrived
//   --pause-s P   after the first message, stop reading the socket for P seconds (a slow
//                 client), then go on: "skipped" counts the frames it was not sent
// Once the last topic has its messages, it is unsubscribed: "after_unsubscribe" counts what
// came on it from 0.3 s to 0.6 s later (what was in the sockets' buffers is in by then).
//   --warm-up W   leave the first W messages of each topic out of the latency (what the
//                 channel held when the client subscribed, and connections settling)
//   --garbage     first send a text that is not a protocol message: the server's status
//                 answers are listed in "statuses" (else a status is an error)
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

// The package is CommonJS; Node hands its exports over as the default import.
const { FoxgloveClient } = wsProtocol;

function options(argv) {
  const o = { url: argv[0], topics: [], messages: 100, seconds: 30, pauseS: 0, garbage: false, warmUp: 0 };
  for (let i = 1; i < argv.length; i += 2) {
    const [k, v] = [argv[i], argv[i + 1]];
    if (k === "--garbage") { o.garbage = true; --i; }
    else if (k === "--topics") o.topics = v.split(",");
    else if (k === "--messages") o.messages = Number(v);
    else if (k === "--seconds") o.seconds = Number(v);
    else if (k === "--pause-s") o.pauseS = Number(v);
    else if (k === "--warm-up") o.warmUp = Number(v);
    else throw new Error(`unknown option ${k}`);
  }
  if (!o.url || o.topics.length === 0) throw new Error("usage: node foxglove_live.mjs URL --topics T1,T2 ...");
  return o;
}

function percentile(sorted, p) {
  return sorted.length ? sorted[Math.min(sorted.length - 1, Math.ceil(p * sorted.length) - 1)] : null;
}

async function main() {
  const o = options(process.argv.slice(2));
  const ws = new WebSocket(o.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const out = { url: o.url, server: null, protocol: null, advertised: 0, topics: {}, statuses: [], errors: [] };
  const bySubscription = new Map(); // subscription id -> {topic, reader, stats}
  const last = o.topics[o.topics.length - 1];
  let paused = false;
  let complete = false;
  const done = new Promise((resolve) => {
    const timer = setTimeout(() => { out.errors.push(`timed out after ${o.seconds} s`); resolve(); }, o.seconds * 1000);
    client.on("open", () => {
      out.protocol = ws.protocol;
      if (o.garbage) ws.send("this is not a protocol message");
    });
    client.on("error", (e) => out.errors.push(`error: ${e.message}`));
    client.on("close", () => {
      clearTimeout(timer);
      if (!complete) out.errors.push("the server closed the connection");
      resolve();
    });
    client.on("serverInfo", (info) => { out.server = info.name; });
    client.on("status", (s) => (o.garbage ? out.statuses : out.errors).push(`status ${s.level}: ${s.message}`));
    client.on("advertise", (channels) => {
      out.advertised += channels.length;
      for (const topic of o.topics) {
        const c = channels.find((x) => x.topic === topic);
        if (!c) continue;
        const stats = { schema: c.schemaName, messages: 0, decoded: 0, failed: 0, frames: null, jumps: 0,
          latencies: [], kinds: {}, instances: new Map() };
        out.topics[topic] = stats;
        const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
        bySubscription.set(client.subscribe(c.id), { topic, reader, stats, lastFrame: null });
      }
    });
    client.on("message", ({ subscriptionId, data }) => {
      const arrived = BigInt(Date.now()) * 1000000n;
      const sub = bySubscription.get(subscriptionId);
      if (!sub) return;
      const s = sub.stats;
      ++s.messages;
      try {
        const m = sub.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        ++s.decoded;
        if (m.header?.frame_index !== undefined) {
          const f = Number(m.header.frame_index);
          s.frames = s.frames ? [Math.min(s.frames[0], f), Math.max(s.frames[1], f)] : [f, f];
          const instance = m.muscle ?? m.subject ?? "";
          const before = s.instances.get(instance);
          if (before !== undefined && f > before + 1) ++s.jumps;
          s.instances.set(instance, f);
          s.latencies.push(Number(arrived - BigInt(m.header.source_stamp_ns)) / 1e6);
        }
        for (const e of m.entities ?? []) {
          const kind = e.id.split("/")[0];
          s.kinds[kind] = (s.kinds[kind] ?? 0) + 1;
          // A frame's entity carries its source stamp (bones carry the model's time).
          if (kind !== "bones") {
            const stamp = BigInt(e.timestamp.sec) * 1000000000n + BigInt(e.timestamp.nsec);
            s.latencies.push(Number(arrived - stamp) / 1e6);
          }
        }
      } catch (e) {
        ++s.failed;
        if (out.errors.length < 5) out.errors.push(`${sub.topic}: ${e.message}`);
      }
      if (o.pauseS > 0 && !paused && sub.topic === last) {
        paused = true;
        ws._socket.pause(); // a client that stops reading: the server must not queue for it
        setTimeout(() => { s.messages_before_pause = s.messages; ws._socket.resume(); }, o.pauseS * 1000);
      }
      if (sub.topic === last && s.messages >= o.messages) {
        clearTimeout(timer);
        complete = true; // the close from here on is ours
        resolve();
      }
    });
  });
  await done;
  if (complete) {
    const [id, sub] = [...bySubscription].find(([, x]) => x.topic === last);
    client.unsubscribe(id);
    // What was already on the way (in the sockets' buffers) arrives first; then nothing may.
    await new Promise((r) => setTimeout(r, 300));
    const at = sub.stats.messages;
    await new Promise((r) => setTimeout(r, 300));
    out.after_unsubscribe = sub.stats.messages - at;
  }
  if (complete) client.close();
  for (const s of Object.values(out.topics)) {
    const sorted = s.latencies.slice(o.warmUp).sort((a, b) => a - b);
    s.latency_samples = sorted.length;
    s.latency_median_ms = percentile(sorted, 0.5);
    s.latency_p99_ms = percentile(sorted, 0.99);
    delete s.latencies;
    // Frames of the span that never came, over the instances (muscles) seen.
    s.skipped = s.frames ? (s.frames[1] - s.frames[0] + 1) * s.instances.size - s.messages : 0;
    s.instances = s.instances.size;
  }
  console.log(JSON.stringify(out));
  const failed = Object.values(out.topics).reduce((n, s) => n + s.failed, 0);
  process.exit(out.errors.length === 0 && failed === 0 && Object.keys(out.topics).length === o.topics.length ? 0 : 1);
}

main().catch((e) => {
  console.error(`foxglove_live.mjs: ${e.stack ?? e}`);
  process.exit(1);
});
