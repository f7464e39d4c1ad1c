#!/usr/bin/env bash
# Interrupts hil-rig (SIGINT, as Ctrl-C does) in the middle of a run: it must stop every node and
# leave no process behind; then kills another hil-rig with SIGKILL: its nodes must die with it
# (PR_SET_PDEATHSIG). Usage: rig_interrupt.sh HIL_RIG SCENARIO OUT DOMAIN
set -u
rig=$1 scenario=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; cat "$out"/*.out "$out"/*.err 2>/dev/null; exit 1; }
left() { pgrep -f -- "--domain $1( |\$)" || true; }
wait_started() {  # $1 = stdout file, $2 = pid
  local deadline=$((SECONDS + 90))
  until grep -q "every node is ready" "$1" 2>/dev/null; do
    kill -0 "$2" 2>/dev/null || fail "hil-rig ended before the nodes were ready"
    ((SECONDS < deadline)) || fail "the nodes were not ready within 90 s"
    sleep 0.1  # polling a file that hil-rig writes
  done
}
wait_gone() {  # $1 = domain: every node of it ends within 10 s
  local deadline=$((SECONDS + 10))
  while [[ -n "$(left "$1")" ]]; do
    ((SECONDS < deadline)) || fail "processes left behind: $(left "$1")"
    sleep 0.1
  done
}

"$rig" run "$scenario" --out "$out/int" --domain "$domain" --no-progress >"$out/int.out" 2>"$out/int.err" &
pid=$!
wait_started "$out/int.out" "$pid"
kill -INT "$pid"
wait "$pid"
rc=$?
echo "SIGINT: hil-rig exit code $rc"
[[ $rc -ne 0 ]] || fail "an interrupted run exited 0"
grep -q "interrupted" "$out/int.err" || fail "hil-rig did not say it was interrupted"
wait_gone "$domain"

d2=$((domain + 1))
"$rig" run "$scenario" --out "$out/kill" --domain "$d2" --no-progress >"$out/kill.out" 2>"$out/kill.err" &
pid=$!
wait_started "$out/kill.out" "$pid"
kill -KILL "$pid"
wait "$pid" 2>/dev/null
wait_gone "$d2"
echo "PASS: interrupted and killed runs leave no process behind"
