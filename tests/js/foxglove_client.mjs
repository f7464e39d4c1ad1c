// A Foxglove WebSocket client built on @foxglove/ws-protocol (the library Foxglove itself uses):
// connects to hil-monitor's live view, subscribes to every channel it advertises, decodes every
// message with the channel's own OMG IDL schema (@foxglove/omgidl-serialization), and stops when
// each topic of --want has MIN messages (exit 0) or at the deadline (exit 1, saying which fell
// short). It checks the serverInfo, that every channel is cdr with an omgidl schema, that every
// message decodes, that the message timestamp is the sample's sample_time_ns, and that the
// server's time (capability "time") moves.
//
//   node foxglove_client.mjs URL --want T1,T2,... [--min N] [--timeout S]
//
// Prints one JSON line: {"channels": N, "counts": {...}, "decoded": N, "times": N}.
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i < 0 ? dflt : args[i + 1];
};
if (args.length < 1 || args[0].startsWith("--")) {
  console.error("usage: node foxglove_client.mjs URL --want T1,T2,... [--min N] [--timeout S]");
  process.exit(2);
}
const url = args[0];
const want = (opt("--want", "") || "").split(",").filter((t) => t);
const min = Number(opt("--min", "5"));
const timeoutS = Number(opt("--timeout", "30"));

const failures = [];
const counts = {};
const channels = new Map(); // channel id -> {topic, reader}
const subscriptions = new Map(); // subscription id -> channel id
let serverInfo;
let decoded = 0;
let times = 0;
let lastTime = -1n;

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const finish = (code) => {
  const line = { server: serverInfo?.name, channels: channels.size, counts, decoded, times };
  console.log(JSON.stringify(line));
  for (const f of failures.slice(0, 10)) console.error(`FAIL: ${f}`);
  client.close();
  process.exit(code);
};
const done = () => want.length > 0 && want.every((t) => (counts[t] ?? 0) >= min);
const timer = setTimeout(() => {
  for (const t of want) if ((counts[t] ?? 0) < min) failures.push(`${t}: ${counts[t] ?? 0} messages, expected ${min}`);
  finish(1);
}, timeoutS * 1000);

client.on("error", (e) => {
  failures.push(`connection error: ${e.message ?? e}`);
  clearTimeout(timer);
  finish(1);
});
client.on("serverInfo", (info) => {
  serverInfo = info;
  if (!info.capabilities.includes("time")) failures.push("serverInfo: no time capability");
});
client.on("time", ({ timestamp }) => {
  if (timestamp < lastTime) failures.push(`time went back: ${timestamp} after ${lastTime}`);
  lastTime = timestamp;
  ++times;
});
client.on("advertise", (list) => {
  for (const ch of list) {
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") {
      failures.push(`${ch.topic}: encoding ${ch.encoding}, schema encoding ${ch.schemaEncoding}`);
      continue;
    }
    const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    channels.set(ch.id, { topic: ch.topic, reader });
    subscriptions.set(client.subscribe(ch.id), ch.id);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const ch = channels.get(subscriptions.get(subscriptionId));
  if (!ch) {
    failures.push(`a message for unknown subscription ${subscriptionId}`);
    return;
  }
  try {
    const m = ch.reader.readMessage(data);
    if (BigInt(m.sample_time_ns) !== timestamp && m.sample_time_ns >= 0)
      failures.push(`${ch.topic}: timestamp ${timestamp}, sample_time_ns ${m.sample_time_ns}`);
    ++decoded;
    counts[ch.topic] = (counts[ch.topic] ?? 0) + 1;
  } catch (e) {
    failures.push(`${ch.topic}: does not decode: ${e.message}`);
  }
  if (done()) {
    clearTimeout(timer);
    if (times === 0) failures.push("no time message");
    finish(failures.length ? 1 : 0);
  }
});
