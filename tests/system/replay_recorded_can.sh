#!/usr/bin/env bash
# hil-rig replay --can URI sends the recording's own CAN channel (can/plant, which hil-rig run adds
# from can.log): a 2 s lockstep run, its recording replayed with --can udp:// to a cannelloni
# listener (tests/system/can_listener.py), which must get every frame of the run's can.log, in
# order and intact. (A recording without a CAN channel is refused: replay_can_without_channel.)
# Usage: replay_recorded_can.sh HIL_RIG SCENARIO OUT DOMAIN
set -u
rig=$1 scenario=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
rx_pid=""
trap '[[ -n $rx_pid ]] && kill "$rx_pid" 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do [[ -f $f ]] && { echo "--- $f"; tail -n 20 "$f"; }; done; exit 1; }
sed -e "s/^duration_s: .*/duration_s: 2/" "$scenario" >"$out/two_seconds.yaml"
"$rig" run "$out/two_seconds.yaml" --mode lockstep --out "$out/run" --domain "$domain" --no-progress >"$out/run.out" 2>&1 ||
  fail "hil-rig run failed"
grep -q "added as channel can/plant" "$out/run.out" || fail "hil-rig run did not add the CAN channel"
awk '{print $3}' "$out/run/can.log" >"$out/expected.txt"
n=$(wc -l <"$out/expected.txt")
(( n > 1000 )) || fail "the run's can.log has only $n frames"
port_tx=$((20000 + 4 * domain + 2)) port_rx=$((20000 + 4 * domain + 3))  # past the run's own pair
python3 "$(dirname "$0")/can_listener.py" "$port_rx" "$out/received.txt" "$n" >"$out/listener.out" 2>&1 &
rx_pid=$!
deadline=$((SECONDS + 30))
until grep -q listening "$out/listener.out" 2>/dev/null; do
  kill -0 "$rx_pid" 2>/dev/null || fail "the CAN listener ended"
  ((SECONDS < deadline)) || fail "the CAN listener was not ready within 30 s"
  sleep 0.1
done
timeout 60 "$rig" replay "$out/run/recording.mcap" --topics hil/mission_command --domain "$domain" \
  --can "udp://$port_tx@127.0.0.1:$port_rx" --wait-readers 0 --no-progress >"$out/replay.out" 2>"$out/replay.err"
rc=$?
cat "$out/replay.out"
[[ $rc -eq 0 ]] || fail "hil-rig replay --can exit code $rc"
grep -qE "CAN udp://[^ ]+ +$n / $n \(0 dropped, 0 failed\)" "$out/replay.out" || fail "the replay did not send the $n frames"
wait "$rx_pid"
rx_pid=""
cmp -s "$out/expected.txt" "$out/received.txt" ||
  fail "the frames received ($(wc -l <"$out/received.txt")) differ from can.log's: $(diff "$out/expected.txt" "$out/received.txt" | head -5)"
echo "the $n frames of the recording's can/plant arrived in order and intact"
echo PASS
