// Prints every message of an MCAP recording as one JSON line, decoded with the file's own
// schemas (@mcap/core's streaming reader, @foxglove/omgidl-serialization), in file order:
//   {"topic": ..., "log_time": ..., "sequence": ..., "message": {...}, "cdr": "0001..."}
// 64-bit integers are printed as numbers (JSON has no other kind; they may lose precision past
// 2^53, which log times in ns since the start and counters do not reach), enumerators as their
// values. Used by the shell tests that compare recordings (tests/system/replay_rerecords.sh).
//
//   node mcap_dump.mjs FILE
import { McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import zstd from "@foxglove/wasm-zstd";
import lz4Decompress from "@foxglove/wasm-lz4";
import { readFileSync } from "node:fs";

if (process.argv.length !== 3) {
  console.error("usage: node mcap_dump.mjs FILE");
  process.exit(2);
}
await zstd.isLoaded;
await lz4Decompress.isLoaded;
const reader = new McapStreamReader({
  decompressHandlers: {
    zstd: (d, n) => zstd.decompress(d, Number(n)),
    lz4: (d, n) => lz4Decompress(d, Number(n)),
  },
});
reader.append(readFileSync(process.argv[2]));
const schemas = new Map();
const channels = new Map();
const decoders = new Map();
const replacer = (_k, v) =>
  typeof v === "bigint" ? Number(v) : ArrayBuffer.isView(v) ? Array.from(v, (x) => (typeof x === "bigint" ? Number(x) : x)) : v;
const out = [];
for (let r; (r = reader.nextRecord()) !== undefined; ) {
  if (r.type === "Schema") schemas.set(r.id, r);
  else if (r.type === "Channel") channels.set(r.id, r);
  else if (r.type === "Message") {
    const ch = channels.get(r.channelId);
    if (!decoders.has(ch.schemaId)) {
      const s = schemas.get(ch.schemaId);
      decoders.set(ch.schemaId, new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data))));
    }
    const message = decoders.get(ch.schemaId).readMessage(r.data);
    const cdr = Buffer.from(r.data.buffer, r.data.byteOffset, r.data.byteLength).toString("hex");
    out.push(JSON.stringify({ topic: ch.topic, log_time: r.logTime, sequence: r.sequence, message, cdr }, replacer));
    if (out.length >= 4096) {
      process.stdout.write(out.join("\n") + "\n");
      out.length = 0;
    }
  }
}
if (out.length) process.stdout.write(out.join("\n") + "\n");
