#!/usr/bin/env bash
# Records a real-time run (hil-rig run: its hil-monitor writes recording.mcap), replays that file
# at 5x onto another DDS domain while a second hil-monitor records there, and compares the
# per-topic counts of the two recordings: every topic the replay published must be re-recorded
# as often as it was recorded, and byte for byte: every re-recorded message of a replayed topic
# is the CDR of a message of the original (the replay sends the recorded samples unchanged).
# Then replays the start of the run's can.log onto udp:// (step 6).
#
# What is not compared, and why:
# - hil/verdict is not replayed (--topics lists the other nine): hil-monitor records only the
#   verdicts it publishes itself (it has no hil/verdict reader), so a replayed verdict could not
#   show up in its recording, and its own verdicts are not the original's. Leaving it out also
#   lets the replay start as soon as the monitor's readers have matched (--wait-readers) instead
#   of waiting for a reader of hil/verdict that never comes.
# - The second monitor's own samples: its hil/node_health (node_name replay-monitor) and the
#   alarms it raises itself (source replay-monitor: e.g. "overran its loop" for the replayed
#   health of a node, which the original monitor raised too and which is replayed as well).
#   They are told apart by name in the re-recording (python below reads it).
# - The replay is paced by log time, so samples recorded with the same log time go out back to
#   back. hil-monitor reads hil/node_health (per node), hil/mission_status and, in real time,
#   hil/ground_truth with keep-last-1 QoS: of two samples of one instance with the same log time
#   it may get only the later. In real time the original monitor's first two health samples are
#   both stamped 0, for one. Such a superseded sample may be missing from the re-recording (the
#   table shows how many could be); every other sample must be there.
#
# Usage: replay_rerecords.sh HIL_RIG HIL_MONITOR SCENARIO OUT RUN_DOMAIN REPLAY_DOMAIN
set -u
rig=$1 monitor=$2 scenario=$3 out=$4 d_run=$5 d_replay=${6:-$((d_run + 1))}
js=$(cd "$(dirname "$0")/../js" && pwd)  # mcap_dump.mjs reads the recordings (npm ci --prefix tests/js)
name=replay-monitor
rm -rf "$out" && mkdir -p "$out"
mon_pid="" rx_pid=""
cleanup() {  # what this script started and is still running
  for p in $mon_pid $rx_pid; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$out"/run.out "$out"/run.err "$out"/monitor.log "$out"/replay.out "$out"/replay.err \
           "$out"/replay_can.out "$out"/replay_can.err "$out"/can_listener.out; do
    [[ -f "$f" ]] && { echo "--- $f"; tail -n 40 "$f"; }
  done
  exit 1
}

# 1. The original run; hil-rig ends it (and its nodes) itself, timeout is the last resort.
timeout 240 "$rig" run "$scenario" --mode realtime --out "$out/run" --domain "$d_run" --no-progress \
  >"$out/run.out" 2>"$out/run.err"
echo "hil-rig run exit code $?"
[[ -s "$out/run/recording.mcap" && -s "$out/run/recording.mcap.counts.json" ]] ||
  fail "the run left no recording.mcap and recording.mcap.counts.json"

# 2. The second monitor, recording the replay domain. Its readers exist once it logs
#    "monitoring scenario". At 5x the keep-last-1 topics come every 20 ms: on a loaded machine a
#    monitor (or a replay) that is not scheduled for that long loses one. Both run with
#    SCHED_FIFO where the system allows it (they block on DDS and the clock, never spin).
rt_monitor=() rt_replay=()
if chrt -f 10 true 2>/dev/null; then
  rt_monitor=(--rt-priority 10) rt_replay=(chrt -f 10)
else
  echo "note: SCHED_FIFO refused: the monitor and the replay run without a real-time priority"
fi
"$monitor" --name "$name" --mode realtime --domain "$d_replay" --record "$out/rerecord.mcap" --no-panel \
  --node-timeout 60 --status-period 0.2 "${rt_monitor[@]}" >"$out/monitor.log" 2>&1 &
mon_pid=$!
deadline=$((SECONDS + 60))
until grep -q "monitoring scenario" "$out/monitor.log" 2>/dev/null; do
  kill -0 "$mon_pid" 2>/dev/null || fail "hil-monitor ended before it was ready"
  ((SECONDS < deadline)) || fail "hil-monitor was not ready within 60 s"
  sleep 0.1  # polling a file that hil-monitor writes: there is nothing to block on
done

# 3. The replay (30 s of recording at 5x), after every writer has matched the monitor's readers.
topics=hil/sensor_readings,hil/ground_truth,hil/winch_speed_instructions,hil/winch_states
topics+=,hil/mission_command,hil/mission_ack,hil/mission_status,hil/alarm,hil/node_health
timeout 120 "${rt_replay[@]}" "$rig" replay "$out/run/recording.mcap" --speed 5 --domain "$d_replay" --topics "$topics" \
  --wait-readers 20 --no-progress >"$out/replay.out" 2>"$out/replay.err"
rc=$?
cat "$out/replay.out"
[[ $rc -eq 0 ]] || fail "hil-rig replay exit code $rc"
grep -q "no reader after" "$out/replay.out" && fail "the replay started before the monitor's readers matched"

# 4. Stop the monitor (SIGTERM: it closes its recording and writes the counts). It takes the
#    200 Hz topics only when another topic wakes it (or every 100 ms) and takes nothing after
#    SIGTERM: two more of its status lines (each logged after it took every reader's samples)
#    after the replay ended mean it has taken everything delivered (the replay waited for the
#    reliable readers' acknowledgements).
lines=$(grep -c '\] t = ' "$out/monitor.log")
deadline=$((SECONDS + 20))
until (($(grep -c '\] t = ' "$out/monitor.log") >= lines + 2)); do
  kill -0 "$mon_pid" 2>/dev/null || fail "hil-monitor ended before it was stopped"
  ((SECONDS < deadline)) || fail "hil-monitor wrote no status line within 20 s of the replay's end"
  sleep 0.1
done
kill -TERM "$mon_pid"
deadline=$((SECONDS + 20))
while kill -0 "$mon_pid" 2>/dev/null; do
  ((SECONDS < deadline)) || fail "hil-monitor did not stop within 20 s of SIGTERM"
  sleep 0.1
done
wait "$mon_pid"
rc=$?
mon_pid=""
[[ $rc -eq 0 ]] || fail "hil-monitor exit code $rc after SIGTERM"
[[ -s "$out/rerecord.mcap.counts.json" ]] || fail "the second monitor wrote no counts"

# 5. Compare.
python3 - "$out/run/recording.mcap" "$out/run/recording.mcap.counts.json" "$out/rerecord.mcap" \
  "$out/rerecord.mcap.counts.json" "$out/replay.out" "$name" "$js" <<'EOF' || fail "the counts differ"
import json, subprocess, sys
orig_mcap, orig_counts, rerec, rerec_counts, replay_out, name, js_dir = sys.argv[1:]

def messages(path):
    """(topic, log time, decoded message) of every message, in file order: tests/js/mcap_dump.mjs,
    which reads the file with @mcap/core and decodes it with its own OMG IDL schemas."""
    p = subprocess.run(["node", "mcap_dump.mjs", path], cwd=js_dir, capture_output=True, text=True)
    assert p.returncode == 0, path + ": mcap_dump.mjs: " + p.stderr
    for line in p.stdout.splitlines():
        r = json.loads(line)
        yield r["topic"], r["log_time"], r["message"], r["cdr"]

def count(path):
    """Messages per topic, less the CAN channel hil-rig adds after the run (not the monitor's)."""
    c = {}
    for t, _, _, _ in messages(path):
        if not t.startswith("can/"):
            c[t] = c.get(t, 0) + 1
    return c

def nonzero(path):
    return {k: v for k, v in json.load(open(path)).items() if v}

# The original: its counts, and the samples a keep-last-1 reader may not see (followed by a
# sample of the same instance with the same log time).
orig = json.load(open(orig_counts))
assert count(orig_mcap) == nonzero(orig_counts), "the original recording disagrees with its counts"
keep_last_1 = {"hil/node_health": "node_name", "hil/mission_status": None, "hil/ground_truth": None}
superseded, last, orig_bytes = {}, {}, set()
for t, lt, m, cdr in messages(orig_mcap):
    orig_bytes.add((t, cdr))
    if t in keep_last_1:
        key = (t, m.get(keep_last_1[t]) if keep_last_1[t] else None)
        if last.get(key) == lt:
            superseded[t] = superseded.get(t, 0) + 1
        last[key] = lt

# The re-recording, less the second monitor's own samples.
total, own, foreign_bytes = {}, {}, {}
for t, _, m, cdr in messages(rerec):
    total[t] = total.get(t, 0) + 1
    if m.get("node_name") == name or m.get("source") == name:
        own[t] = own.get(t, 0) + 1
    elif (t, cdr) not in orig_bytes:
        foreign_bytes[t] = foreign_bytes.get(t, 0) + 1
assert total == nonzero(rerec_counts), "the re-recording disagrees with its counts"

# What the replay published: its summary lines "  <topic>  <sent> / <in the file>".
published = {}
for line in open(replay_out):
    f = line.split()
    if len(f) == 4 and f[0].startswith("hil/") and f[2] == "/":
        published[f[0]] = (int(f[1]), int(f[3]))

ok = bool(published)
print(f"{'topic':30} {'recorded':>9} {'replayed':>9} {'re-recorded':>12} {'its own':>8} {'superseded':>11} {'bytes differ':>13}")
for t, (sent, in_file) in sorted(published.items()):
    again, sup, n = total.get(t, 0) - own.get(t, 0), superseded.get(t, 0), orig.get(t, 0)
    differ = foreign_bytes.get(t, 0)
    good = sent == in_file == n and n - sup <= again <= n and differ == 0
    ok &= good
    print(f"{t:30} {n:9} {sent:9} {again:12} {own.get(t, 0):8} {sup:11} {differ:13}  {'ok' if good else 'DIFFERENT'}")
sys.exit(0 if ok else 1)
EOF
# 6. The CAN log onto a CAN transport: the first 3000 frames of the run's can.log (about the first
#    second, with the mission command among the messages), sent on udp:// to a cannelloni
#    listener here, which must get every frame, in order and intact.
#    The run's can.log is stamped with the wall clock (the plant's time plus the offset
#    hil-simulator logs); the replay wants the recording's time base, the plant's time.
offset_ns=$(sed -n 's/.*CAN log .*: stamped with the plant.s time plus \(-\{0,1\}[0-9]*\) ns.*/\1/p' \
  "$out/run/logs/hil-simulator.log" | head -n 1)
[[ -n $offset_ns ]] || fail "hil-simulator's log names no CAN log offset"
head -n 3000 "$out/run/can.log" | python3 -c '
import sys
off = int(sys.argv[1])
for line in sys.stdin:
    stamp, rest = line.split(" ", 1)
    sec, usec = stamp.strip("()").split(".")
    t = int(sec) * 1_000_000 + int(usec) - off // 1000
    sys.stdout.write("(%010d.%06d) %s" % (t // 1_000_000, t % 1_000_000, rest))
' "$offset_ns" >"$out/can_head.log"
awk '{print $3}' "$out/can_head.log" >"$out/can_expected.txt"
port_tx=$((20000 + 4 * d_replay)) port_rx=$((20001 + 4 * d_replay))  # the UDP pair of the replay domain, where no rig runs
python3 "$(dirname "$0")/can_listener.py" "$port_rx" "$out/can_received.txt" 3000 >"$out/can_listener.out" 2>&1 &
rx_pid=$!
deadline=$((SECONDS + 30))
until grep -q listening "$out/can_listener.out" 2>/dev/null; do
  kill -0 "$rx_pid" 2>/dev/null || fail "the CAN listener ended: $(cat "$out/can_listener.out")"
  ((SECONDS < deadline)) || fail "the CAN listener was not ready within 30 s"
  sleep 0.1
done
timeout 60 "$rig" replay "$out/run/recording.mcap" --topics hil/mission_command --domain "$d_replay" \
  --can-log "$out/can_head.log" --can "udp://$port_tx@127.0.0.1:$port_rx" --wait-readers 0 --no-progress \
  >"$out/replay_can.out" 2>"$out/replay_can.err"
rc=$?
cat "$out/replay_can.out"
[[ $rc -eq 0 ]] || fail "hil-rig replay --can-log exit code $rc: $(cat "$out/replay_can.err")"
grep -qE "CAN udp://[^ ]+ +3000 / 3000 \(0 dropped, 0 failed\)" "$out/replay_can.out" ||
  fail "the replay did not send the 3000 frames"
deadline=$((SECONDS + 70))
while kill -0 "$rx_pid" 2>/dev/null; do
  ((SECONDS < deadline)) || fail "the CAN listener did not end"
  sleep 0.1
done
wait "$rx_pid"
rx_pid=""
cmp -s "$out/can_expected.txt" "$out/can_received.txt" ||
  fail "the frames received ($(wc -l <"$out/can_received.txt")) differ from the log's: $(diff "$out/can_expected.txt" "$out/can_received.txt" | head -5)"
echo "the 3000 CAN frames arrived in order and intact"

echo "PASS: every replayed topic was re-recorded as often as it was recorded; the CAN log arrived whole"
