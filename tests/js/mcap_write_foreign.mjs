// Writes an MCAP file as another tool would: @mcap/core's writer, chunks compressed alternately
// with zstd (@foxglove/wasm-zstd) and lz4 (a frame made by Debian's `lz4` command), messages
// encoded by @foxglove/omgidl-serialization from idl/hil.idl. Two rig topics, hil/alarm and
// hil/ground_truth, plus a channel the rig does not know (foreign/text, JSON).
//
//   node mcap_write_foreign.mjs IDL OUT.mcap MESSAGES
//
// Prints the message counts per topic as JSON. Exit 2 on bad usage.
import { McapWriter } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter } from "@foxglove/omgidl-serialization";
import zstd from "@foxglove/wasm-zstd";
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";

if (process.argv.length !== 5) {
  console.error("usage: node mcap_write_foreign.mjs IDL OUT.mcap MESSAGES");
  process.exit(2);
}
const [idlPath, outPath, count] = process.argv.slice(2);
const n = Number(count);
await zstd.isLoaded;
const idl = readFileSync(idlPath, "utf8");
const defs = parseIDL(idl);
const alarmWriter = new MessageWriter("hil::Alarm", defs);
const truthWriter = new MessageWriter("hil::GroundTruth", defs);

const parts = [];
let position = 0n;
const writable = {
  position: () => position,
  write: async (data) => {
    parts.push(Buffer.from(data));
    position += BigInt(data.byteLength);
  },
};
let chunks = 0;
const writer = new McapWriter({
  writable,
  chunkSize: 4096,
  compressChunk: (data) => {
    const lz4 = chunks++ % 2 === 1;
    if (lz4) return { compression: "lz4", compressedData: execFileSync("lz4", ["-c", "-q"], { input: data }) };
    return { compression: "zstd", compressedData: zstd.compress(data, 3) };
  },
});
await writer.start({ profile: "", library: "mcap_write_foreign.mjs" });
const schema = (name) => writer.registerSchema({ name, encoding: "omgidl", data: new TextEncoder().encode(idl) });
const alarmCh = await writer.registerChannel({
  topic: "hil/alarm", messageEncoding: "cdr", schemaId: await schema("hil::Alarm"), metadata: new Map(),
});
const truthCh = await writer.registerChannel({
  topic: "hil/ground_truth", messageEncoding: "cdr", schemaId: await schema("hil::GroundTruth"), metadata: new Map(),
});
const textCh = await writer.registerChannel({ topic: "foreign/text", messageEncoding: "json", schemaId: 0, metadata: new Map() });
const counts = { "hil/alarm": 0, "hil/ground_truth": 0, "foreign/text": 0 };
const eight = (f) => Array.from({ length: 8 }, (_, i) => f(i));
for (let k = 0; k < n; ++k) {
  const t = 1_000_000_000n + BigInt(k) * 10_000_000n;  // 10 ms apart
  const truth = {
    seq: BigInt(k + 1), sample_time_ns: t, publish_time_ns: t + 1000n,
    depth_m: 10 + k * 0.001, heel_rad: 0.001, trim_rad: -0.001,
    depth_rate_m_per_s: 0.02, heel_rate_rad_per_s: 0, trim_rate_rad_per_s: 0,
    cable_tension_n: eight((i) => 1e5 + i), cable_length_m: eight((i) => 50 + i),
    winch_speed_m_per_min: eight(() => 1.5), load_pressure_pa: eight(() => 5e6),
  };
  await writer.addMessage({ channelId: truthCh, sequence: k + 1, logTime: t, publishTime: t + 1000n, data: truthWriter.writeMessage(truth) });
  ++counts["hil/ground_truth"];
  if (k % 10 === 0) {
    const alarm = { seq: BigInt(k / 10 + 1), sample_time_ns: t, publish_time_ns: t + 2000n, severity: 1, source: "foreign", code: 12, text: `foreign alarm ${k}` };
    await writer.addMessage({ channelId: alarmCh, sequence: k / 10 + 1, logTime: t, publishTime: t + 2000n, data: alarmWriter.writeMessage(alarm) });
    ++counts["hil/alarm"];
    await writer.addMessage({ channelId: textCh, sequence: k, logTime: t, publishTime: t, data: new TextEncoder().encode(`{"k":${k}}`) });
    ++counts["foreign/text"];
  }
}
await writer.end();
writeFileSync(outPath, Buffer.concat(parts));
if (chunks < 2) {
  console.error(`only ${chunks} chunk(s): expected both compressions`);
  process.exit(1);
}
console.log(JSON.stringify({ chunks, counts }));
