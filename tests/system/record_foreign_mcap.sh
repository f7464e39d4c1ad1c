#!/usr/bin/env bash
# hil-rig replay reads an MCAP file another tool wrote: @mcap/core's writer with zstd and lz4
# chunks, messages encoded from idl/hil.idl by @foxglove/omgidl-serialization
# (tests/js/mcap_write_foreign.mjs). Checks: exit 0; every message of the two rig topics decoded
# and sent (the counts the writer printed); the unknown channel named and left out.
# Usage: record_foreign_mcap.sh HIL_RIG IDL JS_DIR OUT DOMAIN
set -u
rig=$1 idl=$2 js=$3 out=$4 domain=$5
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do [[ -f $f ]] && { echo "--- $f"; cat "$f"; }; done; exit 1; }
(cd "$js" && node mcap_write_foreign.mjs "$idl" "$out/foreign.mcap" 600) >"$out/write.out" 2>"$out/write.err" ||
  fail "mcap_write_foreign.mjs failed"
cat "$out/write.out"
"$rig" replay "$out/foreign.mcap" --domain "$domain" --speed 100 --wait-readers 0 >"$out/replay.out" 2>"$out/replay.err"
rc=$?
cat "$out/replay.out"
[[ $rc -eq 0 ]] || fail "hil-rig replay exit code $rc"
python3 - "$out/write.out" "$out/replay.out" <<'PY' || fail "the replay did not send what the file holds"
import json, sys
wrote = json.load(open(sys.argv[1]))
assert wrote["chunks"] >= 2, wrote
sent = {}
text = open(sys.argv[2]).read()
for line in text.splitlines():
    f = line.split()
    if len(f) == 4 and f[0].startswith("hil/") and f[2] == "/":
        sent[f[0]] = (int(f[1]), int(f[3]))
for topic in ("hil/alarm", "hil/ground_truth"):
    n = wrote["counts"][topic]
    assert sent.get(topic) == (n, n), f"{topic}: sent {sent.get(topic)}, the file holds {n}"
assert "'foreign/text') is not one of the recorded rig topics" in text, "the unknown channel was not named"
print("replayed every message of both rig topics from zstd and lz4 chunks of @mcap/core")
PY
echo PASS
