// Reads a recording of hil-monitor with @mcap/core's streaming reader and checks it:
// every channel has a schema, every message is JSON, log times never go backwards, the
// message count of each topic equals what hil-monitor says it recorded (FILE.counts.json).
//
//   node mcap_check.mjs FILE [--counts COUNTS.json] [--truncated] [--min-last-log-time-ns N]
//
// --truncated: the writer was killed, so the file may end anywhere; the records before the
// cut are checked, and with --min-last-log-time-ns the last message must be at least that late.
// Exit 0 when every check holds, 1 with the failures listed, 2 on bad usage.
import { McapStreamReader } from "@mcap/core";
import { readFileSync } from "node:fs";

const args = process.argv.slice(2);
if (args.length < 1 || args[0].startsWith("--")) {
  console.error("usage: node mcap_check.mjs FILE [--counts COUNTS.json] [--truncated] [--min-last-log-time-ns N]");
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

const failures = [];
const fail = (m) => failures.push(m);
const bytes = readFileSync(file);
const reader = new McapStreamReader({ validateCrcs: true });
// Feed it in pieces, as a live reader of a growing file would.
const piece = 1 << 16;
const schemas = new Map();
const channels = new Map();
const counts = new Map();
let statistics;
let footer = false;
let lastLogTime = -1n;
let messages = 0;
let backwards = 0;
let badJson = 0;
for (let at = 0; at < bytes.length; at += piece) {
  reader.append(bytes.subarray(at, Math.min(bytes.length, at + piece)));
  for (let r; (r = reader.nextRecord()) !== undefined; ) {
    switch (r.type) {
      case "Schema":
        schemas.set(r.id, r);
        break;
      case "Channel":
        channels.set(r.id, r);
        if (!schemas.has(r.schemaId)) fail(`channel ${r.topic} names schema ${r.schemaId}, which is not before it`);
        else if (schemas.get(r.schemaId).encoding !== "jsonschema" || schemas.get(r.schemaId).data.length === 0)
          fail(`channel ${r.topic}: its schema is not a JSON Schema`);
        if (r.messageEncoding !== "json") fail(`channel ${r.topic}: message encoding ${r.messageEncoding}`);
        break;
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
        try {
          JSON.parse(new TextDecoder().decode(r.data));
        } catch {
          ++badJson;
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
if (channels.size === 0) fail("no channel");
if (backwards > 0) fail(`${backwards} messages have a log time before the previous one`);
if (badJson > 0) fail(`${badJson} messages are not JSON`);
if (!truncated) {
  if (!footer || !reader.done()) fail("the file does not end with a footer and the closing magic");
  if (!statistics) fail("no Statistics record in the summary");
  else {
    if (statistics.messageCount !== BigInt(messages))
      fail(`Statistics says ${statistics.messageCount} messages, the file holds ${messages}`);
    for (const [id, ch] of channels) {
      const n = statistics.channelMessageCounts.get(id) ?? 0n;
      if (n !== BigInt(counts.get(ch.topic) ?? 0)) fail(`Statistics: ${ch.topic} ${n}, file ${counts.get(ch.topic) ?? 0}`);
    }
  }
}
if (countsFile) {
  const expected = JSON.parse(readFileSync(countsFile, "utf8"));
  for (const [topic, n] of Object.entries(expected)) {
    if (![...channels.values()].some((c) => c.topic === topic)) fail(`topic ${topic} has no channel`);
    if ((counts.get(topic) ?? 0) !== n) fail(`${topic}: hil-monitor recorded ${n}, the file holds ${counts.get(topic) ?? 0}`);
  }
}
if (minLast !== undefined && lastLogTime < BigInt(minLast))
  fail(`the last message is at ${lastLogTime} ns, earlier than ${minLast} ns`);

const summary = [...counts].map(([t, n]) => `${t}=${n}`).join(" ");
console.log(`${file}: ${channels.size} channels, ${schemas.size} schemas, ${messages} messages, last log time ${lastLogTime} ns${truncated ? " (cut short)" : ""}`);
console.log(`  ${summary}`);
if (failures.length) {
  for (const f of failures) console.error(`FAIL: ${f}`);
  process.exit(1);
}
console.log("ok");
