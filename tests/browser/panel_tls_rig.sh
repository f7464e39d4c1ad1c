#!/usr/bin/env bash
# The operator panel over TLS, with an operator and a viewer, against a real rig: the dry run
# (rig/dry_run.yaml, real time, no mission) for 40 s with hil-monitor given a self-signed
# certificate, a CA of operators' client certificates with bob's (all made here with the openssl
# command) and an operators file (alice and bob, by their tokens' SHA-256 digests). Headless
# Chromium (tests/browser/panel_tls_test.mjs) opens the panel at https://, in three browser
# contexts: alice unlocks with her token and commands, bob commands by his client certificate
# alone, the viewer's buttons stay disabled and the commands it sends over its own WebSocket,
# bypassing the page, are refused. Then: hil-master's log shows exactly alice's start and
# emergency stop and bob's hold, each under hil-monitor/panel/NAME, none from a viewer;
# hil-monitor's log names them and the viewer's refusals; the run's summary.json lists the
# three commands under their operators' names.
# Usage: panel_tls_rig.sh HIL_RIG OUT DOMAIN JS_DIR
#   Chromium: $HIL_CHROMIUM (default /usr/bin/chromium); node: $HIL_NODE_JS (default node on PATH);
#   JS_DIR holds node_modules (npm ci --prefix JS_DIR).
set -u
if (($# != 4)); then echo "usage: panel_tls_rig.sh HIL_RIG OUT DOMAIN JS_DIR"; exit 2; fi
rig=$1 out=$2 domain=$3 js=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
duration=40                      # s of rig time: start-up, the browser steps (about 10 s), and room
chromium=${HIL_CHROMIUM:-/usr/bin/chromium}
rm -rf "$out" && mkdir -p "$out/artifacts" "$out/tls"
failures=()

# shellcheck source=dry_run_lib.sh
source "$here/dry_run_lib.sh"
trap stop_rig EXIT

require_tools playwright-core
[[ -x "$chromium" ]] || fail "Chromium not found: '$chromium' (install chromium, or set HIL_CHROMIUM to its path)"
command -v openssl >/dev/null || fail "openssl not found (apt-get install openssl)"
export HIL_CHROMIUM=$chromium HIL_JS_DIR=$js

# The certificate (for 127.0.0.1, one day) and alice's token, kept in the operators file only as
# its digest.
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 1 -subj "/CN=127.0.0.1" \
  -addext "subjectAltName=IP:127.0.0.1" -keyout "$out/tls/key.pem" -out "$out/tls/cert.pem" \
  >"$out/tls/openssl.out" 2>&1 || fail "openssl could not make a certificate: $(cat "$out/tls/openssl.out")"
alice_token=$(openssl rand -hex 16)
alice_digest=$(printf %s "$alice_token" | sha256sum | cut -d' ' -f1)
bob_digest=$(openssl rand -hex 16 | tr -d '\n' | sha256sum | cut -d' ' -f1)  # bob's token: unused, he has a certificate
printf 'operators:\n  alice: {token_sha256: %s}\n  bob: {token_sha256: %s}\n' "$alice_digest" "$bob_digest" \
  >"$out/tls/operators.yaml"
# The CA of operators' certificates, and bob's, signed by it.
{
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 1 -subj "/CN=panel test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign" \
    -keyout "$out/tls/ca-key.pem" -out "$out/tls/ca.pem" &&
    openssl req -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -subj "/CN=bob" \
      -keyout "$out/tls/bob-key.pem" -out "$out/tls/bob.csr" &&
    openssl x509 -req -in "$out/tls/bob.csr" -CA "$out/tls/ca.pem" -CAkey "$out/tls/ca-key.pem" \
      -CAcreateserial -days 1 -out "$out/tls/bob.pem"
} >>"$out/tls/openssl.out" 2>&1 || fail "openssl could not make the client certificates: $(cat "$out/tls/openssl.out")"

# The rig file: rig/rig.yaml with the monitor given the certificate and the operators file.
monitor_line='--panel-file, "{out}/panel.json"'
tls_args="$monitor_line, --tls-cert, \"$out/tls/cert.pem\", --tls-key, \"$out/tls/key.pem\", --operators, \"$out/tls/operators.yaml\", --tls-client-ca, \"$out/tls/ca.pem\""
[[ $(grep -cF -- "$monitor_line" "$here/../../rig/rig.yaml") == 1 ]] ||
  fail "rig/rig.yaml has not exactly one '$monitor_line' (the monitor's args) to add the TLS options to"
sed "s|--panel-file, \"{out}/panel.json\"|$tls_args|" "$here/../../rig/rig.yaml" >"$out/rig.yaml"

start_dry_run "$duration" --rig "$out/rig.yaml"
[[ "$url" == https://* ]] || fail "the panel is at '$url', expected https://"
[[ -z "$token" ]] || fail "panel.json holds a token '$token', expected none (operators file only)"

echo "--- panel_tls_test.mjs against $url"
timeout 120 "$node" "$here/panel_tls_test.mjs" --url "$url" --token "$alice_token" --operator alice \
  --cert-operator bob --cert "$out/tls/bob.pem" --cert-key "$out/tls/bob-key.pem" \
  --out "$out/artifacts" 2>&1 | tee "$out/panel_tls_test.out"
rc=${PIPESTATUS[0]}
((rc == 0)) || failures+=("panel_tls_test.mjs (exit code $rc)")

# hil-master received alice's two commands and bob's one, under their names, and nothing from a viewer.
master_log=$out/run/logs/hil-master.log
monitor_log=$out/run/logs/hil-monitor.log
panel_commands() { grep -E "command [0-9]+ from '[^']*panel/" "$master_log" 2>/dev/null; }
deadline=$((SECONDS + 5))
until (($(panel_commands | wc -l) >= 3)) || ((SECONDS >= deadline)); do
  sleep 0.1  # hil-master's log is the only signal of what it received
done
echo "--- commands from the panel in $master_log"
panel_commands
n=$(panel_commands | wc -l)
((n == 3)) ||
  failures+=("hil-master received $n commands from the panel, expected 3 (alice's start and emergency stop, bob's hold)")
n_alice=$(panel_commands | grep -c "from 'hil-monitor/panel/alice'")
n_bob=$(panel_commands | grep -c "from 'hil-monitor/panel/bob' (kind 1,")
((n_alice == 2 && n_bob == 1)) ||
  failures+=("of the panel's commands hil-master received, $n_alice are alice's (expected 2), $n_bob bob's hold (expected 1)")
echo "--- the monitor's log of the panel's commands"
grep -E "panel hil-monitor/panel/(alice|bob|viewer-c[0-9]+): (command|refused)|certificate of operator" "$monitor_log"
grep -qE "panel hil-monitor/panel/alice: command [0-9]+ \(emergency_stop\) sent to hil-master" "$monitor_log" ||
    failures+=("hil-monitor's log does not name alice for her emergency stop")
grep -qE "panel hil-monitor/panel/bob: command [0-9]+ \(hold\) sent to hil-master" "$monitor_log" ||
  failures+=("hil-monitor's log does not name bob for his hold")
grep -qE "presented the certificate of operator bob" "$monitor_log" ||
  failures+=("hil-monitor's log does not say bob came with his certificate")
n_refused=$(grep -cE "panel hil-monitor/panel/viewer-c[0-9]+: refused command \(not authorised" "$monitor_log")
((n_refused >= 2)) || failures+=("hil-monitor's log has $n_refused refusals of a viewer's command, expected 2")

# The run ends by itself after $duration s (plus start-up and its report).
deadline=$((SECONDS + duration + 60))
while kill -0 "$rig_pid" 2>/dev/null && ((SECONDS < deadline)); do
  sleep 0.2  # polling a process: bash's wait has no deadline
done
if kill -0 "$rig_pid" 2>/dev/null; then
  failures+=("hil-rig did not end within $((duration + 60)) s: SIGINT")
  stop_rig
else
  wait "$rig_pid"
  echo "hil-rig exit code $? (the dry run's verdict fails: expected)"
fi
rig_pid=

# The summary names the operator of each command.
summary=$out/run/summary.json
acted=$("$node" -e '
  const s = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const panel = (s.commands_acted_on ?? []).filter((c) => c.issuer.includes("/panel/"));
  console.log(panel.map((c) => c.issuer).join(" "));' "$summary" 2>&1)
echo "summary.json commands_acted_on from the panel: $acted"
[[ "$acted" == "hil-monitor/panel/alice hil-monitor/panel/bob hil-monitor/panel/alice" ]] ||
  failures+=("summary.json's commands from the panel are '$acted', expected alice's start, bob's hold, alice's stop")

if ((${#failures[@]})); then
  for f in "${failures[@]}"; do echo "FAIL: $f"; done
  exit 1
fi
echo "PASS: over TLS alice (token) and bob (certificate) command under their names, a viewer commands nothing"
