#!/usr/bin/env bash
# Every node stops within 1 s of SIGTERM in every state: alone in lockstep
# (each waits to join, for writers or participants that never come), and running in real time.
# Usage: node_stop_on_sigterm.sh BIN_DIR OUT DOMAIN
set -u
bin=$1 out=$2 domain=$3
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.log; do echo "--- $f"; tail -20 "$f"; done; exit 1; }
can_a="udp://$((20000 + 4 * domain))@127.0.0.1:$((20001 + 4 * domain))"
can_b="udp://$((20001 + 4 * domain))@127.0.0.1:$((20000 + 4 * domain))"
check() {  # check NAME READY_REGEX CMD...: starts CMD, waits for READY in its log, SIGTERM, times the exit
  local name=$1 ready=$2
  shift 2
  "$@" >"$out/$name.log" 2>&1 &
  local pid=$!
  local deadline=$((SECONDS + 30))
  until grep -qsE "$ready" "$out/$name.log"; do
    kill -0 "$pid" 2>/dev/null || fail "$name ended before it was ready (exit $(wait "$pid"; echo $?))"
    ((SECONDS < deadline)) || fail "$name: '$ready' not in its log within 30 s"
    sleep 0.05  # polling the node's log: there is nothing to block on
  done
  local t0 t1
  t0=$(date +%s%N)
  kill -TERM "$pid"
  wait "$pid"
  local rc=$?
  t1=$(date +%s%N)
  local ms=$(((t1 - t0) / 1000000))
  echo "$name: stopped in $ms ms, exit code $rc"
  [[ $rc -eq 0 ]] || fail "$name: exit code $rc after SIGTERM, expected 0"
  ((ms <= 1000)) || fail "$name: $ms ms to stop after SIGTERM, more than 1 s"
}
common=(--domain "$domain" --dds-profile loopback)
check simulator-joining "waiting for" "$bin/hil-simulator" --mode lockstep "${common[@]}" --can "$can_a"
check master-joining "waiting for the first sample" "$bin/hil-master" --mode lockstep "${common[@]}"
check speed-controller-joining "waiting for the time master" "$bin/hil-speed-controller" --mode lockstep "${common[@]}" --can "$can_b"
check monitor-joining "waiting for the first sample" "$bin/hil-monitor" --mode lockstep "${common[@]}" --no-panel
check simulator-running "running in real time" "$bin/hil-simulator" --mode realtime "${common[@]}" --can "$can_a"
check master-running "running in real time" "$bin/hil-master" --mode realtime "${common[@]}"
check speed-controller-running "running in real time" "$bin/hil-speed-controller" --mode realtime "${common[@]}" --can "$can_b"
check monitor-running "monitoring scenario" "$bin/hil-monitor" --mode realtime "${common[@]}" --no-panel
echo "PASS: every node stopped within 1 s of SIGTERM, joining and running"
