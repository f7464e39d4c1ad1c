#!/usr/bin/env bash
# The distributed rig inside the VM stage's guest (docs/vm.md), run by run_in_vm.sh:
#
#   tests/vm/run_in_vm.sh tests/vm/guest_rig.sh [--build DIR] [--hil-rig PATH]
#       [--scenario FILE | --duration S | --measure S] [--domain N] [--frames N]
#       [--rig FILE | --node-timeout S]
#
# Runs, in the guest, with the CAN link on a real kernel's vcan0 through SocketCAN:
#   hil-rig run [SCENARIO] --can socketcan://vcan0 --out $HIL_VM_RESULTS/run --domain N --no-progress
# (lockstep, every node its own process, DDS over the guest's lo with the loopback profile)
# while `candump -ta -n FRAMES vcan0` (default 2000) records the first frames in the
# background, as evidence that the rig's CAN traffic went over vcan0. Passes (exit 0) when
# hil-rig exits 0 and candump saw frames on vcan0.
#
# Scenario:
#   (none)         the built-in default scenario (rig/scenarios/default.yaml, 1380 s simulated)
#   --scenario F   that file
#   --duration S   a copy of rig/scenarios/default.yaml with duration_s: S, written to
#                  $HIL_VM_RESULTS/default-Ss.yaml (hil-rig has no duration flag). The dive
#                  (10 m to 40 m at 1.5 m/min) cannot reach 40 m in a shorter run, so the copy
#                  sets criteria.final_depth_error_m to 30 m; the other Section II.E criteria
#                  (cruise speed error, heel, trim, critical alarms) keep their defaults.
#   --measure S    a short measuring dive of S simulated seconds (10 m towards 12 m at
#                  1.5 m/min, final_depth_error_m 5, require_cruise false), written to
#                  $HIL_VM_RESULTS/measure-Ss.yaml: to learn the VM's speed factor.
# Rig: unless --rig FILE, a copy of rig/rig.yaml whose hil-monitor gets --node-timeout S
# (default 60; see below why), written to $HIL_VM_RESULTS/rig-vm.yaml.
# Environment: HIL_RIG_VM_DURATION (= --duration), HIL_RIG_VM_TIMEOUT (limit for hil-rig, s,
# default 3000), HIL_RIG_VM_NODE_TIMEOUT (= --node-timeout), HIL_RIG (= --hil-rig),
# HIL_BUILD_DIR (= --build).
# Leaves in $HIL_VM_RESULTS: run/ (hil-rig's output: summary.json, junit.xml, logs/*.log),
# rig.out (hil-rig's console), candump.txt, candump_ids.txt, rig_vm.txt (wall time, speed).
set -uo pipefail
t_start=$SECONDS

here="$(cd "$(dirname "${HIL_VM_SCRIPT:-${BASH_SOURCE[0]}}")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="${HIL_BUILD_DIR:-$PWD}"
hil_rig="${HIL_RIG:-}"
scenario=""
duration="${HIL_RIG_VM_DURATION:-}"
measure=""
domain=50
frames=2000
rig_file=""
node_timeout="${HIL_RIG_VM_NODE_TIMEOUT:-60}"
while (($#)); do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --hil-rig) hil_rig="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --measure) measure="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --rig) rig_file="$2"; shift 2 ;;
    --node-timeout) node_timeout="$2"; shift 2 ;;
    *) echo "guest_rig.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
iface=vcan0
res="${HIL_VM_RESULTS:-}"
[[ -n $hil_rig ]] || hil_rig="$build/rig/hil-rig"

failures=0
fail() { echo "guest_rig.sh: FAIL: $*" >&2; failures=$((failures + 1)); }
note() { echo "guest_rig.sh [+$((SECONDS - t_start)) s]: $*"; }
die() { echo "guest_rig.sh: ERROR: $*" >&2; exit 1; }

[[ ${HIL_VM:-} == 1 && -n $res ]] || die "runs inside the VM only: tests/vm/run_in_vm.sh $0 ..."
[[ -x $hil_rig ]] || die "hil-rig not found at $hil_rig (--hil-rig, --build)"
for tool in candump timeout awk sed; do
  command -v "$tool" >/dev/null || die "$tool not found in the host tree (install can-utils, coreutils)"
done
ip link show "$iface" >/dev/null 2>&1 || die "no $iface in the guest"
# DDS (the loopback profile) runs over lo; the guest's /init brings it up.
if ! ip link show lo 2>/dev/null | grep -q 'state UNKNOWN\|state UP\|<[^>]*UP'; then
  ip link set lo up 2>/dev/null || true
fi
ip link show lo 2>/dev/null | grep -q '<[^>]*UP' || die "lo is not up in the guest (DDS's loopback profile needs it)"
ip -4 addr show lo 2>/dev/null | grep -q '127\.0\.0\.1' || note "warning: lo has no 127.0.0.1 (ip -4 addr show lo: $(ip -4 addr show lo 2>&1 | tr '\n' ' '))"
note "$(uname -r), $(nproc) vCPU, $(awk '/MemTotal/ {print int($2/1024)}' /proc/meminfo) MiB; $iface and lo up"

# --- the scenario --------------------------------------------------------------------------
default_yaml="$src/rig/scenarios/default.yaml"
scen_args=()
if [[ -n $measure ]]; then
  scenario="$res/measure-${measure}s.yaml"
  cat >"$scenario" <<EOF
# Written by tests/vm/guest_rig.sh --measure: a short dive to measure the VM's speed factor.
name: vm-measure
description: 10 m towards 12 m at 1.5 m/min for $measure s (speed of the rig under qemu)
mode: lockstep
seed: 1
duration_s: $measure
initial: {depth_m: 10.0, heel_deg: 0.0, trim_deg: 0.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 12, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 5, require_cruise: false}
EOF
elif [[ -n $duration ]]; then
  [[ -f $default_yaml ]] || die "no $default_yaml to shorten"
  grep -qE '^duration_s:' "$default_yaml" || die "$default_yaml has no top-level duration_s"
  ! grep -qE '^criteria:' "$default_yaml" || die "$default_yaml has its own criteria: the shortened copy would need them merged"
  scenario="$res/default-${duration}s.yaml"
  {
    echo "# Written by tests/vm/guest_rig.sh --duration $duration: rig/scenarios/default.yaml with"
    echo "# duration_s $duration (hil-rig has no duration flag); the dive cannot reach 40 m in a shorter"
    echo "# run, so final_depth_error_m is relaxed to 30 m; the other criteria are Section II.E's."
    sed -E "s/^duration_s:[[:space:]]*[0-9.]+/duration_s: $duration/" "$default_yaml"
    echo "criteria: {final_depth_error_m: 30.0}"
  } >"$scenario"
fi
if [[ -n $scenario ]]; then
  [[ -f $scenario ]] || die "scenario $scenario not found"
  scen_args=("$scenario")
  sim_s="$(sed -nE 's/^duration_s:[[:space:]]*([0-9.]+).*/\1/p' "$scenario" | head -1)"
  note "scenario $scenario (duration_s $sim_s)"
else
  sim_s="$(sed -nE 's/^duration_s:[[:space:]]*([0-9.]+).*/\1/p' "$default_yaml" | head -1)"
  note "the built-in default scenario (duration_s ${sim_s:-?})"
fi
# The rig: hil-monitor reports a node "stopped" (a CRITICAL alarm, which fails the run) when
# its NodeHealth is silent for --node-timeout s of WALL time (default 3), but in lockstep the
# nodes publish NodeHealth every health period of SIMULATED time (1 s). Under qemu's software
# emulation the rig runs slower than 1/3 of real time, so every node is reported stopped
# again and again although it is running (measured: 60 critical alarms in a 60 s dive). Unless
# --rig is given, the run uses a copy of rig/rig.yaml whose monitor gets --node-timeout S
# (default 60, the most hil-monitor accepts; HIL_RIG_VM_NODE_TIMEOUT; 0 = the built-in rig,
# unchanged). 30 s was not enough
# when other jobs loaded the 2 host cores (the rig then ran at 0.04x, over 25 s of wall time
# per simulated second). hil-rig itself still notices a node that dies (it is its child).
rig_args=()
if [[ -z $rig_file && $node_timeout != 0 ]]; then
  rig_src="$src/rig/rig.yaml"
  [[ -f $rig_src ]] || die "no $rig_src to copy"
  rig_file="$res/rig-vm.yaml"
  awk -v t="$node_timeout" '
    /^  [a-z_]+:/ { in_mon = ($1 == "monitor:"); in_args = 0 }
    in_mon && /^    args:/ { in_args = 1 }
    in_mon && in_args && !done && /\]$/ { sub(/\]$/, ", --node-timeout, \"" t "\"]"); done = 1 }
    { print }
    END { if (!done) exit 1 }' "$rig_src" >"$rig_file" || die "could not add --node-timeout to the monitor's args of $rig_src"
  note "rig: $rig_file (rig/rig.yaml, the monitor with --node-timeout $node_timeout: lockstep health is in simulated time)"
fi
[[ -n $rig_file ]] && rig_args=(--rig "$rig_file")

# --- candump in the background, listening before the rig starts ------------------------------
dump="$res/candump.txt"
: >"$dump"
candump -ta -n "$frames" "$iface" >"$dump" 2>&1 &
dump_pid=$!
# candump has bound its socket when vcan0 has a receiver in the kernel's list (nothing else
# listens yet); the first candump over 9p takes seconds to start under emulation.
listening=0
for ((i = 0; i < 300; i++)); do
  if grep -qs "$iface" /proc/net/can/rcvlist_all 2>/dev/null; then listening=1; break; fi
  kill -0 "$dump_pid" 2>/dev/null || break
  sleep 0.1
done
if ((listening)); then
  note "candump -ta -n $frames $iface listening (pid $dump_pid)"
else
  note "warning: could not see candump's receiver in /proc/net/can/rcvlist_all; starting anyway"
fi

# --- the rig ---------------------------------------------------------------------------------
out="$res/run"
rm -rf "$out"
cmd=("$hil_rig" run "${scen_args[@]}" "${rig_args[@]}" --can "socketcan://$iface" --out "$out" --domain "$domain" --no-progress)
note "running: ${cmd[*]}"
t0=$(date +%s.%N)
timeout -k 10 "${HIL_RIG_VM_TIMEOUT:-3000}" "${cmd[@]}" 2>&1 | tee "$res/rig.out"
rig_rc=${PIPESTATUS[0]}
t1=$(date +%s.%N)
wall="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"
if [[ $rig_rc == 0 ]]; then
  note "hil-rig exited 0 after $wall s"
else
  fail "hil-rig exited with $rig_rc after $wall s (124: killed after ${HIL_RIG_VM_TIMEOUT:-3000} s)"
fi

# The speed factor: simulated seconds over wall seconds (the run's own figure from its last
# progress line, and the whole run including starting the nodes).
last_t="$(grep -oE 't = +[0-9.]+ / [0-9.]+ s' "$res/rig.out" | tail -1 | awk '{print $3}')"
rig_speed="$(grep -oE '[0-9.]+x real time' "$res/rig.out" | tail -1)"
overall="$(awk -v s="${last_t:-0}" -v w="$wall" 'BEGIN { if (w > 0) printf "%.2f", s / w; else print "?" }')"
{
  echo "wall_s=$wall"
  echo "simulated_s=${last_t:-?}"
  echo "speed_overall=${overall}x (simulated / wall, node start-up included)"
  echo "speed_rig=${rig_speed:-?} (hil-rig's last progress line)"
  echo "rc=$rig_rc"
} >"$res/rig_vm.txt"
note "speed: ${last_t:-?} s simulated in $wall s wall = ${overall}x overall; hil-rig says ${rig_speed:-?}"

# --- candump's evidence ----------------------------------------------------------------------
for ((i = 0; i < 20; i++)); do kill -0 "$dump_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$dump_pid" 2>/dev/null; then
  kill "$dump_pid" 2>/dev/null
  partial=" (stopped after the run: fewer than $frames frames)"
fi
wait "$dump_pid" 2>/dev/null
n_frames=$(grep -cE "^ *\([0-9.]+\) +$iface +[0-9A-F]+ +\[" "$dump" || true)
awk -v ifc="$iface" '$2 == ifc { n[$3]++ } END { for (id in n) printf "%s %d\n", id, n[id] }' "$dump" | sort >"$res/candump_ids.txt"
n_ids=$(wc -l <"$res/candump_ids.txt")
if ((n_frames > 0)); then
  note "candump recorded $n_frames frames on $iface${partial:-}, $n_ids IDs: $(awk '{printf "%s(%d) ", $1, $2}' "$res/candump_ids.txt")"
  note "first frames: "
  head -5 "$dump"
  echo "..."
  tail -3 "$dump"
  dbc="$src/interfaces/can/hil.dbc"
  if [[ -f $dbc ]]; then
    unknown="$(awk 'NR == FNR { if ($1 == "BO_") known[sprintf("%03X", $2)] = 1; next }
                    !($1 in known) { printf "%s ", $1 }' "$dbc" "$res/candump_ids.txt")"
    if [[ -z $unknown ]]; then
      note "every ID candump saw is a message of $(basename "$dbc")"
    else
      note "warning: IDs on $iface that $(basename "$dbc") does not define: $unknown"
    fi
  fi
else
  fail "candump recorded no frame on $iface: the rig's CAN traffic did not go over $iface"
  cat "$dump" >&2
fi

# --- canplayer replays the run's CAN log -------------------------------------------------------
# The simulator's can.log (candump -l, interface vcan0) goes back onto vcan0 with canplayer while
# the project's own CAN reader (can_dbc_tool listen, interfaces/can/bus.hpp over SocketCAN)
# records; it must see the same frames in the same order. The first $replay_n frames (about
# 0.1 s of the run) keep the replay short under emulation.
replay_n="${HIL_RIG_VM_REPLAY_FRAMES:-2000}"
tool="$build/tests/can_dbc_tool"
if ! command -v canplayer >/dev/null; then
  fail "canplayer not found in the host tree (install can-utils)"
elif [[ ! -x $tool ]]; then
  fail "the project's CAN reader $tool is not built"
elif [[ ! -s $out/can.log ]]; then
  fail "the run left no CAN log ($out/can.log): hil-simulator --can-log"
else
  head -n "$replay_n" "$out/can.log" >"$res/replay_in.log"
  n_in=$(wc -l <"$res/replay_in.log")
  : >"$res/replay_reader.out"
  "$tool" listen "socketcan://$iface" "$res/replay_seen.log" "$n_in" 120 >"$res/replay_reader.out" 2>&1 &
  reader_pid=$!
  for ((i = 0; i < 600; i++)); do
    grep -q READY "$res/replay_reader.out" && break
    kill -0 "$reader_pid" 2>/dev/null || break
    sleep 0.1  # the reader's own READY line: nothing to block on across processes
  done
  if grep -q READY "$res/replay_reader.out"; then
    canplayer -I "$res/replay_in.log" || fail "canplayer -I $res/replay_in.log exited $?"
    wait "$reader_pid"
    reader_rc=$?
    awk '{ print toupper($3) }' "$res/replay_in.log" >"$res/replay_in.frames"
    awk '{ print toupper($3) }' "$res/replay_seen.log" >"$res/replay_seen.frames"
    if ((reader_rc == 0)) && cmp -s "$res/replay_in.frames" "$res/replay_seen.frames"; then
      note "canplayer replayed $n_in frames of the run's can.log onto $iface; the project's reader saw the same $n_in frames in order"
    else
      fail "replay: the project's reader saw $(wc -l <"$res/replay_seen.frames") of $n_in frames ($(tail -1 "$res/replay_reader.out")); first difference: $(diff "$res/replay_in.frames" "$res/replay_seen.frames" | head -3 | tr '\n' ' ')"
    fi
  else
    kill "$reader_pid" 2>/dev/null
    fail "the project's CAN reader did not start on $iface: $(cat "$res/replay_reader.out")"
  fi
fi

# --- what the run left -----------------------------------------------------------------------
if [[ -f $out/summary.json ]]; then
  note "summary: $out/summary.json ($(grep -m1 '"passed"' "$out/summary.json" | tr -d ' ,'))"
else
  fail "hil-rig left no $out/summary.json"
fi
if compgen -G "$out/logs/*.log" >/dev/null; then
  for f in "$out"/logs/*.log; do note "log $(basename "$f"): $(wc -l <"$f") lines"; done
  if ((rig_rc != 0)); then
    for f in "$out"/logs/*.log; do echo "--- tail of $f"; tail -15 "$f"; done
  fi
else
  fail "hil-rig left no node logs in $out/logs"
fi

note "done in $((SECONDS - t_start)) s with $failures failure(s)"
((failures == 0))
