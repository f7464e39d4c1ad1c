#!/usr/bin/env bash
# A CAN fault through hil-faultbox between two SocketCAN interfaces, inside the VM stage's guest
# (docs/vm.md, "The fault box on vcan"), run by run_in_vm.sh:
#
#   tests/vm/run_in_vm.sh tests/vm/guest_faultbox.sh [--build DIR] [--domain N]
#
# Makes vcan1 beside the guest's vcan0 and runs, in lockstep,
#   hil-rig run SCENARIO --rig RIG --out $HIL_VM_RESULTS/run --domain N --no-progress
# with a rig file whose CAN is {simulator: socketcan://vcan0, controllers: socketcan://vcan1}:
# the simulator's drives on vcan0, the speed controller on vcan1, hil-faultbox bridging the two.
# The scenario (written to $HIL_VM_RESULTS/faultbox.yaml): a 25 s dive with can_loss on T3
# (every 2nd of its frames, both ways, from 5 s for 5 s). `candump -ta` records each interface
# for the whole run. Passes when hil-rig exits 0 and the loss shows on the wire: what vcan0
# carried of T3 (its TPDO1 0x183 and heartbeat 0x703 from the plant, its RPDO1 0x203 from the
# fault box) less what vcan1 carried, and the other way, add up to the frames hil-faultbox
# reports lost, and every other id is on both interfaces as often.
# Leaves in $HIL_VM_RESULTS: run/ (hil-rig's output), candump_vcan0.txt, candump_vcan1.txt,
# ids_vcan0.txt, ids_vcan1.txt (frames per id), rig.out.
set -uo pipefail
t_start=$SECONDS
here="$(cd "$(dirname "${HIL_VM_SCRIPT:-${BASH_SOURCE[0]}}")" && pwd)"
src="$(cd "$here/../.." && pwd)"
build="${HIL_BUILD_DIR:-$PWD}"
domain=51
while (($#)); do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    *) echo "guest_faultbox.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
res="${HIL_VM_RESULTS:-}"
failures=0
fail() { echo "guest_faultbox.sh: FAIL: $*" >&2; failures=$((failures + 1)); }
note() { echo "guest_faultbox.sh [+$((SECONDS - t_start)) s]: $*"; }
die() { echo "guest_faultbox.sh: ERROR: $*" >&2; exit 1; }
[[ ${HIL_VM:-} == 1 && -n $res ]] || die "runs inside the VM only: tests/vm/run_in_vm.sh $0 ..."
hil_rig="$build/rig/hil-rig"
[[ -x $hil_rig ]] || die "hil-rig not found at $hil_rig (--build)"
[[ -x $build/bin/hil-faultbox ]] || die "hil-faultbox not built in $build/bin"
command -v candump >/dev/null || die "candump not found in the host tree (install can-utils)"
ip link show lo 2>/dev/null | grep -q '<[^>]*UP' || ip link set lo up 2>/dev/null
if ! ip link show vcan1 >/dev/null 2>&1; then
  ip link add dev vcan1 type vcan 2>/dev/null || /sbin/ip link add dev vcan1 type vcan || die "cannot add vcan1"
fi
ip link set up vcan1 || die "cannot set vcan1 up"
note "$(uname -r): vcan0 and vcan1 up"

scenario="$res/faultbox.yaml"
cat >"$scenario" <<'EOF'
# Written by tests/vm/guest_faultbox.sh: every 2nd of T3's frames lost on the wire for 5 s; the
# controllers ride through (never two of its heartbeats in a row, a TPDO1 at most 10 ms old).
name: vm-faultbox
description: can_loss on T3 between vcan0 and vcan1, through hil-faultbox
mode: lockstep
duration_s: 25
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_loss, target: T3, at_s: 5.0, duration_s: 5.0, every_nth: 2}
reactions:
  - {no_alarm: drive3_lost}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false}
EOF
# The rig: the two interfaces, and (as in guest_rig.sh) the monitor's node timeout at 60 s of
# wall time, since under emulation a simulated second of health takes longer than 3 s.
rig_file="$res/rig-faultbox.yaml"
awk '
  /^can:/ { print "can: {simulator: socketcan://vcan0, controllers: socketcan://vcan1}"; skip = 1; next }
  skip && /^[ ]+#/ { next }
  { skip = 0 }
  /^  [a-z_]+:/ { in_mon = ($1 == "monitor:"); in_args = 0 }
  in_mon && /^    args:/ { in_args = 1 }
  in_mon && in_args && !done && /\]$/ { sub(/\]$/, ", --node-timeout, \"60\"]"); done = 1 }
  { print }
  END { if (!done) exit 1 }' "$src/rig/rig.yaml" >"$rig_file" || die "could not write $rig_file from rig/rig.yaml"

# candump writes to the guest's tmpfs (the results directory is 9p: slow writes would make it
# fall behind and the kernel drop frames from its socket) with a large receive buffer; the
# recordings are copied to the results afterwards.
scratch="${TMPDIR:-/run/tmp}/faultbox.$$"
mkdir -p "$scratch"
for ifc in vcan0 vcan1; do
  candump -r 8388608 -ta "$ifc" >"$scratch/candump_$ifc.txt" 2>&1 &
  eval "dump_$ifc=$!"
done
for ((i = 0; i < 300; i++)); do
  [[ $(grep -c 'vcan[01]' /proc/net/can/rcvlist_all 2>/dev/null) -ge 2 ]] && break
  sleep 0.1  # candump's receivers appear in the kernel's list once bound; nothing to block on
done
out="$res/run"
rm -rf "$out"
cmd=("$hil_rig" run "$scenario" --rig "$rig_file" --out "$out" --domain "$domain" --no-progress)
note "running: ${cmd[*]}"
timeout -k 10 600 "${cmd[@]}" 2>&1 | tee "$res/rig.out"
rig_rc=${PIPESTATUS[0]}
sleep 0.5  # the last frames reach candump
kill "$dump_vcan0" "$dump_vcan1" 2>/dev/null
wait 2>/dev/null
cp "$scratch"/candump_vcan*.txt "$res/" && rm -rf "$scratch"
for ifc in vcan0 vcan1; do  # candump -r says so when it could not set the buffer
  grep -qi "error\|setsockopt" "$res/candump_$ifc.txt" && note "candump on $ifc: $(grep -i -m1 'error\|setsockopt' "$res/candump_$ifc.txt")"
done
((rig_rc == 0)) || fail "hil-rig exited with $rig_rc"

count() {  # frames per id on one interface
  awk -v ifc="$1" '$2 == ifc { n[$3]++ } END { for (id in n) printf "%s %d\n", id, n[id] }' "$res/candump_$1.txt" |
    sort >"$res/ids_$1.txt"
}
count vcan0
count vcan1
n() { awk -v id="$2" '$1 == id { print $2 }' "$res/ids_$1.txt" | head -1; }
lost="$(sed -nE 's/.*forwarded; lost ([0-9]+),.*/\1/p' "$out/logs/hil-faultbox.log" | tail -1)"
[[ -n $lost ]] || fail "hil-faultbox logged no counts at its stop ($out/logs/hil-faultbox.log)"
up=$(($(n vcan0 183) + $(n vcan0 703) - $(n vcan1 183) - $(n vcan1 703)))
down=$(($(n vcan1 203) - $(n vcan0 203)))
note "T3 on vcan0 (plant): TPDO1 $(n vcan0 183), heartbeat $(n vcan0 703), RPDO1 $(n vcan0 203)"
note "T3 on vcan1 (cabinet): TPDO1 $(n vcan1 183), heartbeat $(n vcan1 703), RPDO1 $(n vcan1 203)"
note "lost on the wire: $up from the plant, $down from the cabinet; hil-faultbox reports ${lost:-?} lost"
((up > 0 && down > 0)) || fail "no loss of T3's frames on the wire (from the plant $up, from the cabinet $down)"
[[ $((up + down)) == "${lost:-x}" ]] || fail "the wire lost $((up + down)) of T3's frames, hil-faultbox says ${lost:-?}"
others="$(join -a1 -a2 -e 0 -o 0,1.2,2.2 "$res/ids_vcan0.txt" "$res/ids_vcan1.txt" |
  awk '$1 != "183" && $1 != "703" && $1 != "203" && $2 != $3 { printf "%s (%d on vcan0, %d on vcan1) ", $1, $2, $3 }')"
[[ -z $others ]] || fail "ids not on both interfaces as often: $others"
[[ -f $out/summary.json ]] && note "summary: $(grep -m1 '"passed"' "$out/summary.json" | tr -d ' ,')"
note "done in $((SECONDS - t_start)) s with $failures failure(s)"
((failures == 0))
