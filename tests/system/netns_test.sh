#!/usr/bin/env bash
# The "two hosts" proof: the simulator in one Linux network namespace, the controller nodes
# (hil-master, hil-speed-controller, hil-monitor and hil-rig itself) in another, joined by a
# veth pair. DDS discovery (unicast, explicit peers) and the CAN-over-UDP (cannelloni) link
# both cross the veth; the default scenario must pass.
#
#   tests/system/netns_test.sh BUILD_DIR OUT_DIR [HIL_RIG]
#
# BUILD_DIR holds rig/hil-rig and bin/hil-* (hil-rig finds the nodes next to itself and in
# ../bin); HIL_RIG overrides the hil-rig path. Everything the run writes goes to OUT_DIR:
# the two Cyclone DDS profiles, the rig file, and the run itself in OUT_DIR/run.
#
# Exit: hil-rig's exit code (0 = the scenario passed), 1 if the run passed but the evidence
# checks did not (no traffic on the veth, a process left behind), 77 = skipped (not root, no
# `ip netns`, no veth support).
set -u

SKIP=77
log() { printf '[netns] %s\n' "$*"; }
skip() { log "SKIPPED: $*"; exit "$SKIP"; }
die() { log "ERROR: $*"; exit 1; }

[ $# -ge 2 ] || die "usage: $0 BUILD_DIR OUT_DIR [HIL_RIG]"
BUILD_DIR=$1
OUT_DIR=$2
HIL_RIG=${3:-$BUILD_DIR/rig/hil-rig}
DOMAIN=${HIL_NETNS_DOMAIN:-201}
RIG_TIMEOUT_S=${HIL_NETNS_RIG_TIMEOUT_S:-270}   # below ctest's TIMEOUT 300, so clean-up still runs

# --- can this host do it? -------------------------------------------------------------------
[ "$(id -u)" -eq 0 ] || skip "needs root (ip netns); running as uid $(id -u)"
command -v ip >/dev/null 2>&1 || skip "no 'ip' command (iproute2)"
ip netns list >/dev/null 2>&1 || skip "'ip netns' is not available here"
[ -x "$HIL_RIG" ] || die "hil-rig not found or not executable: $HIL_RIG"
for n in hil-simulator hil-master hil-speed-controller hil-monitor; do
  [ -x "$(dirname "$HIL_RIG")/$n" ] || [ -x "$(dirname "$HIL_RIG")/../bin/$n" ] ||
    die "$n not found next to $HIL_RIG or in its ../bin (build it first)"
done

mkdir -p "$OUT_DIR" || die "cannot create $OUT_DIR"
OUT_DIR=$(cd "$OUT_DIR" && pwd)
RUN_DIR=$OUT_DIR/run
rm -rf "$RUN_DIR"

# --- names and addresses (unique per run: the script's pid) ---------------------------------
ID=$$
NS_SIM=hilnsS$ID           # the simulator's "host"
NS_CTL=hilnsC$ID           # the controllers' "host" (and hil-rig's)
IF_SIM=hilvS$ID            # veth end in NS_SIM (<= 15 characters)
IF_CTL=hilvC$ID            # veth end in NS_CTL
# A private /30. Each namespace has its own routing table, so the subnet cannot clash with the
# host's or with another run's (the names above are what must be unique).
IP_SIM=10.201.77.1
IP_CTL=10.201.77.2
PREFIX=30
PORT_SIM=21001             # cannelloni: the simulator binds this, sends to IP_CTL:PORT_CTL
PORT_CTL=21002             # the speed controller binds this, sends to IP_SIM:PORT_SIM
CAN_SIM="udp://$PORT_SIM@$IP_CTL:$PORT_CTL"
CAN_CTL="udp://$PORT_CTL@$IP_SIM:$PORT_SIM"

# Namespaces of earlier runs of this script that were killed before their clean-up (e.g. by a
# ctest timeout: SIGKILL): only our own naming scheme, only if the run that made them is gone.
for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E '^hilns[SC][0-9]+$'); do
  owner=${ns#hilns?}
  if [ "$owner" != "$ID" ] && ! kill -0 "$owner" 2>/dev/null; then
    log "removing stale namespace $ns (its run, pid $owner, is gone)"
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null
    ip netns delete "$ns" 2>/dev/null
  fi
done

EVIDENCE_PID=
# shellcheck disable=SC2317  # invoked by the EXIT trap
cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  [ -n "$EVIDENCE_PID" ] && kill "$EVIDENCE_PID" 2>/dev/null && wait "$EVIDENCE_PID" 2>/dev/null
  for ns in "$NS_CTL" "$NS_SIM"; do
    if [ -e "/var/run/netns/$ns" ]; then
      ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null
      ip netns delete "$ns" 2>/dev/null || log "could not delete namespace $ns"
    fi
  done
  # A veth end still in the host namespace (set-up failed half-way) goes with its peer.
  ip link show "$IF_SIM" >/dev/null 2>&1 && ip link delete "$IF_SIM" 2>/dev/null
  ip link show "$IF_CTL" >/dev/null 2>&1 && ip link delete "$IF_CTL" 2>/dev/null
  exit "$rc"
}
trap cleanup EXIT
RIG_PID=
# shellcheck disable=SC2317  # invoked by the signal traps
on_signal() {
  log "interrupted by SIG$1"
  if [ -n "$RIG_PID" ]; then
    kill -TERM "$RIG_PID" 2>/dev/null   # timeout hands it on to hil-rig
    for _ in $(seq 1 150); do kill -0 "$RIG_PID" 2>/dev/null || break; sleep 0.1; done
  fi
  exit 1
}
trap 'on_signal INT' INT
trap 'on_signal TERM' TERM
trap 'on_signal HUP' HUP

# --- the two "hosts" ------------------------------------------------------------------------
ip netns add "$NS_SIM" 2>"$OUT_DIR/netns.err" || skip "'ip netns add' failed: $(cat "$OUT_DIR/netns.err")"
ip netns add "$NS_CTL" 2>"$OUT_DIR/netns.err" || skip "'ip netns add' failed: $(cat "$OUT_DIR/netns.err")"
ip link add "$IF_SIM" type veth peer name "$IF_CTL" 2>"$OUT_DIR/netns.err" ||
  skip "no veth support: $(cat "$OUT_DIR/netns.err")"
rm -f "$OUT_DIR/netns.err"
set -e
ip link set "$IF_SIM" netns "$NS_SIM"
ip link set "$IF_CTL" netns "$NS_CTL"
ip -n "$NS_SIM" addr add "$IP_SIM/$PREFIX" dev "$IF_SIM"
ip -n "$NS_CTL" addr add "$IP_CTL/$PREFIX" dev "$IF_CTL"
for ns in "$NS_SIM" "$NS_CTL"; do ip -n "$ns" link set lo up; done
ip -n "$NS_SIM" link set "$IF_SIM" up
ip -n "$NS_CTL" link set "$IF_CTL" up
set +e
# The link needs a moment to come up (carrier on both ends; no ping needed: the run is the test).
oper() { ip netns exec "$1" cat "/sys/class/net/$2/operstate" 2>/dev/null; }
for _ in $(seq 1 50); do
  [ "$(oper "$NS_SIM" "$IF_SIM")" = up ] && [ "$(oper "$NS_CTL" "$IF_CTL")" = up ] && break
  sleep 0.1
done
if [ "$(oper "$NS_SIM" "$IF_SIM")" != up ] || [ "$(oper "$NS_CTL" "$IF_CTL")" != up ]; then
  die "the veth did not come up: $IF_SIM $(oper "$NS_SIM" "$IF_SIM"), $IF_CTL $(oper "$NS_CTL" "$IF_CTL")"
fi
log "namespaces: simulator $NS_SIM ($IF_SIM $IP_SIM/$PREFIX), controllers $NS_CTL ($IF_CTL $IP_CTL/$PREFIX)"
log "host namespace sees neither end: $(ip link show "$IF_SIM" >/dev/null 2>&1 && echo "$IF_SIM IS IN THE HOST NS" || echo ok)"

# --- DDS: one Cyclone profile per side, its own veth end, unicast to both sides' addresses ---
dds_profile() {  # FILE INTERFACE
  cat >"$1" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by tests/system/netns_test.sh: one side of the two-namespace rig. Only this side's
     veth end, no multicast, SPDP unicast to both sides. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="$2"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="$IP_SIM"/>
        <Peer address="$IP_CTL"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
EOF
}
DDS_SIM=$OUT_DIR/dds-simulator.xml
DDS_CTL=$OUT_DIR/dds-controllers.xml
dds_profile "$DDS_SIM" "$IF_SIM"
dds_profile "$DDS_CTL" "$IF_CTL"

# --- the rig file: rig/rig.yaml's roles and args; only the wiring differs --------------------
# (dds.profile = the controllers' profile, used by hil-rig and by {dds_profile}; the simulator
# gets its own profile and is wrapped into its namespace; CAN is an explicit UDP pair.)
RIG=$OUT_DIR/rig-two-namespaces.yaml
cat >"$RIG" <<EOF
# Written by tests/system/netns_test.sh: the built-in rig split over two network namespaces.
dds:
  profile: "$DDS_CTL"
can:
  simulator: "$CAN_SIM"
  controllers: "$CAN_CTL"
truth_period_s: 0.1
ready_timeout_s: 30
stop_timeout_s: 5
roles:
  simulator:
    exec: hil-simulator
    wrap: [ip, netns, exec, "$NS_SIM"]
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "$DDS_SIM",
           --can, "{can}", --scenario, "{scenario}", --participants, "{participants}",
           --truth-period, "{truth_period}"]
  master:
    exec: hil-master
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}"]
  speed_controller:
    exec: hil-speed-controller
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --can, "{can}"]
  monitor:
    exec: hil-monitor
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --scenario, "{scenario}", --truth-period, "{truth_period}", --no-panel]
EOF
log "CAN: simulator $CAN_SIM | controllers $CAN_CTL; DDS domain $DOMAIN, profiles $DDS_SIM, $DDS_CTL"

stat_of() { ip netns exec "$1" cat "/sys/class/net/$2/statistics/$3" 2>/dev/null || echo 0; }
counters() {  # LABEL
  log "veth counters $1:"
  for pair in "$NS_SIM:$IF_SIM" "$NS_CTL:$IF_CTL"; do
    local ns=${pair%%:*} dev=${pair#*:}
    printf '[netns]   %-14s %-14s rx_packets %8s rx_bytes %10s tx_packets %8s tx_bytes %10s\n' "$ns" "$dev" \
      "$(stat_of "$ns" "$dev" rx_packets)" "$(stat_of "$ns" "$dev" rx_bytes)" \
      "$(stat_of "$ns" "$dev" tx_packets)" "$(stat_of "$ns" "$dev" tx_bytes)"
  done
}
counters "before the run"
declare -A BEFORE
for pair in "$NS_SIM:$IF_SIM" "$NS_CTL:$IF_CTL"; do
  for k in rx_packets tx_packets; do BEFORE[$pair:$k]=$(stat_of "${pair%%:*}" "${pair#*:}" $k); done
done

# --- evidence while running: which namespace each node is in, the sockets --------------------
evidence() {
  local sim_log=$RUN_DIR/logs/hil-simulator.log
  for _ in $(seq 1 240); do
    [ -s "$sim_log" ] && [ -n "$(ip netns pids "$NS_SIM" 2>/dev/null)" ] && [ -n "$(ip netns pids "$NS_CTL" 2>/dev/null)" ] && break
    sleep 0.5
  done
  sleep 5   # let the nodes find each other and the lockstep start
  {
    echo "[evidence] while running (t = $(date +%T)):"
    for ns in "$NS_SIM" "$NS_CTL"; do
      for pid in $(ip netns pids "$ns" 2>/dev/null); do
        printf '[evidence]   pid %-7s %-22s ip netns identify: %s\n' "$pid" \
          "$(cat /proc/"$pid"/comm 2>/dev/null)" "$(ip netns identify "$pid" 2>/dev/null)"
      done
    done
    echo "[evidence]   the script itself (host namespace): ip netns identify $$ = '$(ip netns identify $$ 2>/dev/null)'"
    for ns in "$NS_SIM" "$NS_CTL"; do
      echo "[evidence]   UDP sockets in $ns (ss -uanp):"
      ip netns exec "$ns" ss -uanp 2>/dev/null | sed 's/^/[evidence]     /' | head -40
    done
    echo "[evidence]   first lines of the simulator's log:"
    head -5 "$sim_log" 2>/dev/null | sed 's/^/[evidence]     /'
  } >"$OUT_DIR/evidence.txt" 2>&1
  cat "$OUT_DIR/evidence.txt"
}
evidence &
EVIDENCE_PID=$!

# --- the run --------------------------------------------------------------------------------
log "running: ip netns exec $NS_CTL $HIL_RIG run --rig $RIG --out $RUN_DIR --domain $DOMAIN --no-progress"
T0=$(date +%s.%N)
# In the background and waited for, so that a signal to this script is acted on at once: the
# trap passes it on to hil-rig (through timeout), which stops its nodes; the EXIT trap then
# removes whatever is left.
timeout -k 10 "$RIG_TIMEOUT_S" ip netns exec "$NS_CTL" "$HIL_RIG" run --rig "$RIG" --out "$RUN_DIR" \
  --domain "$DOMAIN" --no-progress </dev/null &
RIG_PID=$!
wait "$RIG_PID"
RC=$?
RIG_PID=
T1=$(date +%s.%N)
log "hil-rig exit code $RC, wall time $(awk -v a="$T0" -v b="$T1" 'BEGIN{printf "%.1f", b-a}') s"
[ "$RC" -eq 124 ] && log "hil-rig did not finish within ${RIG_TIMEOUT_S} s (killed by timeout)"
[ "$RC" -eq "$SKIP" ] && RC=1   # never let a failing run look like a skip
kill "$EVIDENCE_PID" 2>/dev/null
wait "$EVIDENCE_PID" 2>/dev/null
EVIDENCE_PID=
FAIL=0

# --- after the run --------------------------------------------------------------------------
if [ -f "$RUN_DIR/commands.txt" ]; then
  log "command lines (from $RUN_DIR/commands.txt):"
  sed 's/^/[netns]   /' "$RUN_DIR/commands.txt"
fi
counters "after the run"
for pair in "$NS_SIM:$IF_SIM" "$NS_CTL:$IF_CTL"; do
  log "ip -n ${pair%%:*} -s link show ${pair#*:}:"
  ip -n "${pair%%:*}" -s link show "${pair#*:}" | sed 's/^/[netns]   /'
done
for pair in "$NS_SIM:$IF_SIM" "$NS_CTL:$IF_CTL"; do
  for k in rx_packets tx_packets; do
    now=$(stat_of "${pair%%:*}" "${pair#*:}" $k)
    d=$((now - ${BEFORE[$pair:$k]}))
    if [ "$d" -le 0 ]; then
      log "FAIL: no $k on ${pair#*:} in ${pair%%:*} during the run"
      FAIL=1
    fi
  done
done
# The simulator's CAN (cannelloni) traffic crossed: its UDP bus reports frames both ways.
if [ -f "$RUN_DIR/logs/hil-simulator.log" ]; then
  log "simulator log (last lines):"
  tail -5 "$RUN_DIR/logs/hil-simulator.log" | sed 's/^/[netns]   /'
fi

# Nothing of this run may be left: the namespaces must be empty now hil-rig has returned.
left=
for _ in $(seq 1 30); do
  left=$( (ip netns pids "$NS_SIM"; ip netns pids "$NS_CTL") 2>/dev/null | tr '\n' ' ')
  [ -z "${left// /}" ] && break
  sleep 0.1
done
if [ -n "${left// /}" ]; then
  log "FAIL: processes left in the namespaces after hil-rig returned:"
  for pid in $left; do log "  pid $pid $(tr '\0' ' ' </proc/"$pid"/cmdline 2>/dev/null)"; done
  FAIL=1
fi
# ... nor anywhere else (a node started outside the namespaces would name this run's folder).
stray=$(pgrep -f -- "$RUN_DIR/" 2>/dev/null | tr '\n' ' ')
if [ -n "${stray// /}" ]; then
  log "FAIL: processes of this run still running outside the namespaces:"
  for pid in $stray; do log "  pid $pid $(tr '\0' ' ' </proc/"$pid"/cmdline 2>/dev/null)"; done
  # shellcheck disable=SC2086  # a list of pids
  kill -9 $stray 2>/dev/null
  FAIL=1
fi
[ "$FAIL" -eq 0 ] && log "no hil-* process of this run is left"

if [ "$RC" -eq 0 ] && [ "$FAIL" -ne 0 ]; then RC=1; fi
if [ "$RC" -eq 0 ]; then
  log "PASSED: the default scenario passed with the simulator in $NS_SIM and the controllers in $NS_CTL"
else
  log "FAILED (exit code $RC); logs in $RUN_DIR/logs"
fi
exit "$RC"
