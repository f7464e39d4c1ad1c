#!/usr/bin/env bash
# DDS Security on the full rig (docs/operating.md, "DDS Security"):
#  1. `hil-rig pki init` makes the PKI; with `dds.security` in the rig file the default scenario
#     passes in lockstep, DDS_FAULT_SCENARIO (hil-faultbox between the domains) too, and
#     SCENARIO_RT passes in real time;
#  2. while the real-time run goes on, participants that do not belong try what a hostile tester
#     did on an open rig, and fail:
#     - without a certificate: its START to 100 m at 3.5 m/min and its EMERGENCY_STOP find no
#       reader and get no ack (the run passes: neither took effect), its forged sensor readings
#       find no reader;
#     - with the monitor's certificate and permissions: it cannot publish winch instructions;
#     - with the simulator's: it cannot publish mission commands;
#     and, so that the test could fail, one with the monitor's identity does reach hil-master (its
#     command is refused for its issuer, and acknowledged);
#     hil-rig replay with the `replay` identity reaches a secured hil-master, without it nothing;
#  3. a tampered and an expired permissions document are refused at start: hil-rig exits 2 naming
#     the file, and hil-master given a profile with them does not start.
# Usage: rig_secured.sh HIL_RIG FORGE HIL_MASTER RIG_YAML SCENARIO_RT DDS_FAULT_SCENARIO OUT DOMAIN
set -u
rig=$1 forge=$2 master=$3 rig_yaml=$4 scenario_rt=$5 dds_fault=$6 out=$7 domain=$8
rm -rf "$out" && mkdir -p "$out"
fail() {
  echo "FAIL: $*"
  for f in "$out"/*.out "$out"/*.err; do [[ -f $f ]] && { echo "--- $f"; tail -20 "$f"; }; done
  exit 1
}
pki=$out/pki
"$rig" pki init "$pki" >"$out/pki.out" 2>"$out/pki.err" || fail "hil-rig pki init failed"
secured_rig() {  # rig file with dds.security: $1
  sed "s|^  profile: loopback .*|  profile: loopback\n  security: $1|" "$rig_yaml" >"$2"
  grep -q "security: $1" "$2" || fail "could not put dds.security in $2"
}
secured_rig "$pki" "$out/rig.yaml"

# 1. Lockstep, the default scenario.
"$rig" run --rig "$out/rig.yaml" --domain "$domain" --out "$out/lockstep" --no-progress \
  >"$out/lockstep.out" 2>"$out/lockstep.err" || fail "the default scenario did not pass secured in lockstep"
grep -q "PASSED" "$out/lockstep.out" || fail "no PASSED in lockstep"
echo "lockstep: $(grep -E '^[a-z0-9-]+: PASSED' "$out/lockstep.out")"

# 1b. The fault box secured: a scenario with DDS faults bridges the plant's domain to the cabinet's.
"$rig" run "$dds_fault" --rig "$out/rig.yaml" --domain "$domain" --out "$out/faultbox" --no-progress \
  >"$out/faultbox.out" 2>"$out/faultbox.err" || fail "the DDS-fault scenario did not pass secured (hil-faultbox)"
grep -q "hil-faultbox" "$out/faultbox.out" || fail "hil-faultbox did not run"
echo "faultbox: $(grep -E '^[a-z0-9_-]+: PASSED' "$out/faultbox.out")"

# 2. Real time, with the intruders.
"$rig" run "$scenario_rt" --rig "$out/rig.yaml" --domain "$domain" --out "$out/realtime" --no-progress \
  >"$out/realtime.out" 2>"$out/realtime.err" &
run_pid=$!
for _ in $(seq 1 600); do  # the monitor writes panel.json once the rig is up (60 s at most)
  [[ -s "$out/realtime/panel.json" ]] && break
  kill -0 "$run_pid" 2>/dev/null || break
  sleep 0.1
done
[[ -s "$out/realtime/panel.json" ]] || fail "the secured real-time rig did not come up"
profile() { "$rig" pki profile "$pki" "$1" --out "$out/$1.xml" >/dev/null || fail "pki profile $1"; }
profile monitor
profile simulator

"$forge" --domain "$domain" --topic mission_command --count 1 --wait-readers-s 5 --expect-ack \
  >"$out/no_cert_command.out" 2>&1
rc=$?
[[ $rc -eq 5 ]] || fail "an unauthenticated START: exit $rc, expected 5 (no ack)"
grep -q "fewer than 1 readers" "$out/no_cert_command.out" || fail "an unauthenticated participant discovered hil-master"
"$forge" --domain "$domain" --topic mission_command --kind emergency_stop --count 1 --wait-readers-s 3 --expect-ack \
  >"$out/no_cert_stop.out" 2>&1
rc=$?
[[ $rc -eq 5 ]] || fail "an unauthenticated EMERGENCY_STOP: exit $rc, expected 5 (no ack)"
"$forge" --domain "$domain" --topic sensor_readings --count 5 --wait-readers-s 3 >"$out/no_cert_sensors.out" 2>&1
rc=$?
[[ $rc -eq 3 ]] || fail "unauthenticated sensor readings: exit $rc, expected 3 (no reader matched)"
"$forge" --domain "$domain" --topic winch_speed_instructions --dds-profile "$out/monitor.xml" --count 1 \
  --wait-readers-s 3 >"$out/monitor_instructions.out" 2>&1
rc=$?
[[ $rc -eq 4 ]] || fail "the monitor's identity publishing winch instructions: exit $rc, expected 4 (refused)"
"$forge" --domain "$domain" --topic mission_command --dds-profile "$out/simulator.xml" --count 1 \
  --wait-readers-s 3 >"$out/simulator_command.out" 2>&1
rc=$?
[[ $rc -eq 4 ]] || fail "the simulator's identity publishing a mission command: exit $rc, expected 4 (refused)"
"$forge" --domain "$domain" --topic mission_command --dds-profile "$out/monitor.xml" --count 1 --readers 2 \
  --wait-readers-s 10 --expect-ack >"$out/monitor_command.out" 2>&1
rc=$?
[[ $rc -eq 0 ]] || fail "the monitor's identity got no ack from hil-master (exit $rc): the test cannot tell"
grep -q "refused issuer not accepted" "$out/monitor_command.out" || fail "hil-master did not refuse the issuer"

wait "$run_pid"
rc=$?
[[ $rc -eq 0 ]] || fail "the secured real-time run did not pass (exit $rc)"
n=$(grep -c -E "command [0-9]+ from 'intruder'" "$out/realtime/logs/hil-master.log")
[[ $n -eq 1 ]] || fail "hil-master's log shows $n commands from 'intruder', expected 1 (the monitor identity's)"
echo "realtime: $(grep -E '^[a-z0-9-]+: PASSED' "$out/realtime.out"); the intruders: no reader, no ack, refused writers"

# 2b. hil-rig replay with the replay identity reaches a secured hil-master; without it, nothing.
"$rig" pki profile "$pki" master --out "$out/master.xml" >/dev/null || fail "pki profile master"
"$master" --domain "$domain" --dds-profile "$out/master.xml" >"$out/replay_master.out" 2>&1 &
master_pid=$!
"$rig" replay "$out/realtime/recording.mcap" --domain "$domain" --dds-security "$pki" --topics hil/sensor_readings \
  --speed 10 --wait-readers 15 --no-progress >"$out/replay_secured.out" 2>&1 || fail "the secured replay failed"
! grep -q "no reader after" "$out/replay_secured.out" || fail "the secured replay found no reader in hil-master"
"$rig" replay "$out/realtime/recording.mcap" --domain "$domain" --topics hil/sensor_readings --speed 10 \
  --wait-readers 3 --no-progress >"$out/replay_open.out" 2>&1 || fail "the open replay failed"
grep -q "no reader after" "$out/replay_open.out" || fail "an unsecured replay found a reader in the secured hil-master"
kill "$master_pid"; wait "$master_pid" 2>/dev/null
echo "replay: secured, it reached hil-master; unsecured, it found no reader"

# 3. A tampered and an expired permissions document.
# refused_at_start KIND MESSAGE: hil-rig with the PKI $out/pki_KIND exits 2 with MESSAGE, and
# hil-master given the good profile with pki_KIND's master permissions does not start.
refused_at_start() {
  local kind=$1 message=$2
  secured_rig "$out/pki_$kind" "$out/rig_$kind.yaml"
  "$rig" run --rig "$out/rig_$kind.yaml" --domain "$domain" --out "$out/$kind" --no-progress \
    >"$out/$kind.out" 2>"$out/$kind.err"
  rc=$?
  [[ $rc -eq 2 ]] || fail "a $kind permissions document: hil-rig exit $rc, expected 2"
  grep -q "pki_$kind/master/permissions.p7s: $message" "$out/$kind.err" ||
    fail "hil-rig's message does not name the $kind document"
  "$rig" pki profile "$pki" master --out "$out/master_$kind.xml" >/dev/null || fail "pki profile master"
  sed -i "s|$pki/master/permissions.p7s|$out/pki_$kind/master/permissions.p7s|" "$out/master_$kind.xml"
  timeout 20 "$master" --domain "$domain" --dds-profile "$out/master_$kind.xml" >"$out/master_$kind.out" 2>&1
  rc=$?
  [[ $rc -ne 0 && $rc -ne 124 ]] || fail "hil-master started with a $kind permissions document (exit $rc)"
  grep -q "DDS Security refused the participant" "$out/master_$kind.out" || fail "hil-master's message ($kind)"
}
cp -a "$pki" "$out/pki_tampered"
sed -i 's|<topic>hil/winch_speed_instructions</topic>|<topic>hil/sensor_readings</topic>|' \
  "$out/pki_tampered/master/permissions.p7s"
refused_at_start tampered "its signature does not verify"

cp -a "$pki" "$out/pki_expired"
from=$(date -u -d '800 days ago' +%Y-%m-%dT%H:%M:%S) to=$(date -u -d '400 days ago' +%Y-%m-%dT%H:%M:%S)
sed -i -e "s|<not_before>[^<]*</not_before>|<not_before>$from</not_before>|" \
  -e "s|<not_after>[^<]*</not_after>|<not_after>$to</not_after>|" "$out/pki_expired/master/permissions.xml"
openssl smime -sign -text -in "$out/pki_expired/master/permissions.xml" -out "$out/pki_expired/master/permissions.p7s" \
  -signer "$pki/permissions_ca.pem" -inkey "$pki/permissions_ca.key" || fail "could not sign the expired document"
refused_at_start expired "its grant expired at $to"
echo "PASS: tampered and expired permissions refused at start: $(head -1 "$out/expired.err")"
