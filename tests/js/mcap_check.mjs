// Checks a recording of hil-monitor with tools the rig did not write: @mcap/core's streaming
// reader (every record in file order, as a live reader of a growing file sees it) and its
// indexed reader (through the summary's chunk indexes, as Foxglove opens a file), and
// @foxglove/omgidl-serialization, which decodes every message with the file's own OMG IDL schema.
//
//   node mcap_check.mjs FILE [--counts COUNTS.json] [--truncated] [--min-last-log-time-ns N]
//                            [--can-log CAN.log]
//
// Checks: every channel has an omgidl schema and message encoding cdr; every message decodes,
// with the record's sequence and publish time equal to the decoded seq and publish_time_ns; log
// times never go backwards; the message count of each topic equals what hil-monitor says it
// recorded (COUNTS.json). For a complete file also: the footer and closing magic; zstd chunks
// with message indexes; the Statistics; the indexed reader finds every message the streaming
// reader found, channel by channel; a Metadata record "run"; the attachments.
// --truncated: the writer was killed, so the file may end anywhere; the records before the cut
// are checked, and with --min-last-log-time-ns the last message must be at least that late.
// --can-log: the CAN channels' frames must equal the candump log's, frame for frame.
// Exit 0 when every check holds, 1 with the failures listed, 2 on bad usage.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import zstd from "@foxglove/wasm-zstd";
import lz4Decompress from "@foxglove/wasm-lz4";
import { open, readFileSync } from "node:fs";
import { promisify } from "node:util";

const args = process.argv.slice(2);
if (args.length < 1 || args[0].startsWith("--")) {
  console.error(
    "usage: node mcap_check.mjs FILE [--counts COUNTS.json] [--truncated] [--min-last-log-time-ns N] [--can-log CAN.log]",
  );
  process.exit(2);
}
const file = args[0];
const opt = (name) => {
  const i = args.indexOf(name);
  return i < 0 ? undefined : args[i + 1];
};
const truncated = args.includes("--truncated");
const countsFile = opt("--counts");
const minLast = opt("--min-last-log-time-ns");
const canLog = opt("--can-log");

await zstd.isLoaded;
await lz4Decompress.isLoaded;
const decompressHandlers = {
  zstd: (data, size) => zstd.decompress(data, Number(size)),
  lz4: (data, size) => lz4Decompress(data, Number(size)),
};

const failures = [];
const fail = (m) => failures.push(m);
const MAX_REPORTED = 5;
let reported = 0;
const failOnce = (m) => {
  if (reported++ < MAX_REPORTED) fail(m);
};

// --- decoding: one MessageReader per schema ------------------------------------------------
const readers = new Map();
function readerFor(schema) {
  if (!readers.has(schema.id)) {
    const text = new TextDecoder().decode(schema.data);
    readers.set(schema.id, new MessageReader(schema.name, parseIDL(text)));
  }
  return readers.get(schema.id);
}

// --- pass 1: the streaming reader ----------------------------------------------------------
const bytes = readFileSync(file);
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
const piece = 1 << 16;
const schemas = new Map();
const channels = new Map();
const counts = new Map();
const decoded = new Map(); // topic -> [{logTime, message}] for the CAN check
let statistics;
let footer = false;
let lastLogTime = -1n;
let messages = 0;
let backwards = 0;
let undecodable = 0;
let mismatched = 0;
try {
  for (let at = 0; at < bytes.length; at += piece) {
    stream.append(bytes.subarray(at, Math.min(bytes.length, at + piece)));
    for (let r; (r = stream.nextRecord()) !== undefined; ) {
      switch (r.type) {
        case "Schema":
          schemas.set(r.id, r);
          break;
        case "Channel": {
          channels.set(r.id, r);
          const s = schemas.get(r.schemaId);
          if (!s) fail(`channel ${r.topic} names schema ${r.schemaId}, which is not before it`);
          else if (s.encoding !== "omgidl" || s.data.length === 0) fail(`channel ${r.topic}: its schema is not OMG IDL`);
          if (r.messageEncoding !== "cdr") fail(`channel ${r.topic}: message encoding ${r.messageEncoding}`);
          break;
        }
        case "Message": {
          const ch = channels.get(r.channelId);
          if (!ch) {
            fail(`message on unknown channel ${r.channelId}`);
            break;
          }
          counts.set(ch.topic, (counts.get(ch.topic) ?? 0) + 1);
          ++messages;
          if (r.logTime < lastLogTime) ++backwards;
          lastLogTime = r.logTime;
          let m;
          try {
            m = readerFor(schemas.get(ch.schemaId)).readMessage(r.data);
          } catch (e) {
            ++undecodable;
            failOnce(`${ch.topic}: a message does not decode: ${e.message}`);
            break;
          }
          if (BigInt.asUintN(32, BigInt(m.seq)) !== BigInt(r.sequence) || BigInt(m.publish_time_ns) !== r.publishTime) {
            ++mismatched;
            failOnce(`${ch.topic}: decoded seq ${m.seq} / publish ${m.publish_time_ns}, record ${r.sequence} / ${r.publishTime}`);
          }
          if (canLog && ch.topic.startsWith("can/")) {
            if (!decoded.has(ch.topic)) decoded.set(ch.topic, []);
            decoded.get(ch.topic).push(m);
          }
          break;
        }
        case "Statistics":
          statistics = r;
          break;
        case "Footer":
          footer = true;
          break;
      }
    }
  }
} catch (e) {
  if (!truncated) fail(`the streaming reader stops: ${e.message}`);
}
if (channels.size === 0) fail("no channel");
if (backwards > 0) fail(`${backwards} messages have a log time before the previous one`);
if (undecodable > 0) fail(`${undecodable} messages do not decode with their schema`);
if (mismatched > 0) fail(`${mismatched} messages decode to a seq or publish time other than their record's`);

// --- pass 2: the indexed reader (a complete file) ------------------------------------------
let indexedSummary = "";
if (!truncated) {
  if (!footer || !stream.done()) fail("the file does not end with a footer and the closing magic");
  if (!statistics) fail("no Statistics record in the summary");
  else {
    if (statistics.messageCount !== BigInt(messages))
      fail(`Statistics says ${statistics.messageCount} messages, the file holds ${messages}`);
    for (const [id, ch] of channels) {
      const n = statistics.channelMessageCounts.get(id) ?? 0n;
      if (n !== BigInt(counts.get(ch.topic) ?? 0)) fail(`Statistics: ${ch.topic} ${n}, file ${counts.get(ch.topic) ?? 0}`);
    }
  }
  const fd = await promisify(open)(file, "r");
  const { read } = await import("node:fs");
  const pread = promisify(read);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await pread(fd, buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  try {
    const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    if (indexed.chunkIndexes.length === 0 && messages > 0) fail("no chunk index");
    const compressions = new Set(indexed.chunkIndexes.map((c) => c.compression));
    if (messages > 0 && !(compressions.size === 1 && compressions.has("zstd")))
      fail(`chunk compression ${[...compressions].join(", ")}; expected zstd`);
    const noIndex = indexed.chunkIndexes.filter((c) => c.messageIndexOffsets.size === 0).length;
    if (noIndex > 0) fail(`${noIndex} chunks without message indexes`);
    const icounts = new Map();
    let inOrder = 0n;
    let ibackwards = 0;
    for await (const m of indexed.readMessages()) {
      const topic = indexed.channelsById.get(m.channelId).topic;
      icounts.set(topic, (icounts.get(topic) ?? 0) + 1);
      if (m.logTime < inOrder) ++ibackwards;
      inOrder = m.logTime;
    }
    if (ibackwards > 0) fail(`the indexed reader yields ${ibackwards} messages out of log-time order`);
    for (const topic of new Set([...counts.keys(), ...icounts.keys()]))
      if ((icounts.get(topic) ?? 0) !== (counts.get(topic) ?? 0))
        fail(`${topic}: the indexed reader finds ${icounts.get(topic) ?? 0}, the streaming reader ${counts.get(topic) ?? 0}`);
    const metadata = [];
    for await (const md of indexed.readMetadata()) metadata.push(md);
    const run = metadata.find((m) => m.name === "run");
    if (!run) fail("no Metadata record named run");
    else
      for (const key of ["scenario", "seed", "mode", "params_sha256", "rig_version", "rig_commit"])
        if (!run.metadata.has(key)) fail(`the run metadata has no ${key}`);
    const attachments = [];
    for await (const a of indexed.readAttachments()) attachments.push(a.name);
    indexedSummary = `${indexed.chunkIndexes.length} zstd chunks; metadata ${metadata.map((m) => m.name).join(", ")}; attachments ${attachments.join(", ")}`;
  } catch (e) {
    fail(`the indexed reader fails: ${e.message}`);
  }
}

// --- COUNTS.json, the last log time, the CAN log ---------------------------------------------
if (countsFile) {
  const expected = JSON.parse(readFileSync(countsFile, "utf8"));
  for (const [topic, n] of Object.entries(expected)) {
    if (![...channels.values()].some((c) => c.topic === topic)) fail(`topic ${topic} has no channel`);
    if ((counts.get(topic) ?? 0) !== n) fail(`${topic}: hil-monitor recorded ${n}, the file holds ${counts.get(topic) ?? 0}`);
  }
}
if (minLast !== undefined && lastLogTime < BigInt(minLast))
  fail(`the last message is at ${lastLogTime} ns, earlier than ${minLast} ns`);
let canSummary = "";
if (canLog) {
  // candump -l lines: "(sec.usec) iface ID#DATA" (ID#R for remote frames).
  const lines = readFileSync(canLog, "utf8").split("\n").filter((l) => l.length > 0);
  const fromLog = lines.map((l) => l.split(" ")[2]);
  const hex = (b) => [...b].map((x) => x.toString(16).toUpperCase().padStart(2, "0")).join("");
  const fromMcap = [];
  for (const [, batches] of decoded)
    for (const b of batches)
      for (const f of b.frames) {
        const wide = f.extended || f.error; // candump: 8 hex digits for 29-bit ids and error frames
        const id = f.id.toString(16).toUpperCase().padStart(wide ? 8 : 3, "0");
        fromMcap.push(f.remote ? `${id}#R` : `${id}#${hex(f.data.slice(0, f.dlc))}`);
      }
  if (fromMcap.length !== fromLog.length) fail(`the CAN channels hold ${fromMcap.length} frames, ${canLog} ${fromLog.length}`);
  const n = Math.min(fromMcap.length, fromLog.length);
  let differ = 0;
  for (let i = 0; i < n; ++i)
    if (fromMcap[i] !== fromLog[i]) {
      if (differ++ < MAX_REPORTED) fail(`CAN frame ${i}: ${fromMcap[i]} in the recording, ${fromLog[i]} in ${canLog}`);
    }
  canSummary = `; CAN: ${fromMcap.length} frames equal to ${canLog}'s`;
}

const summary = [...counts].map(([t, n]) => `${t}=${n}`).join(" ");
console.log(
  `${file}: ${channels.size} channels, ${schemas.size} schemas, ${messages} messages decoded, last log time ${lastLogTime} ns${truncated ? " (cut short)" : ""}${canSummary}`,
);
console.log(`  ${summary}`);
if (indexedSummary) console.log(`  indexed: ${indexedSummary}`);
if (failures.length) {
  for (const f of failures) console.error(`FAIL: ${f}`);
  process.exit(1);
}
console.log("ok");
