# Sourced by panel_rig.sh and ws_load.sh: a dry run of the rig (rig/dry_run.yaml, real time, no
# mission) under test, and how to stop it. The caller sets rig, out, domain, js and here first.
#   start_dry_run DURATION [ARG...]
#                            copies the scenario with duration_s DURATION into $out, starts
#                            hil-rig run in the background (rig_pid) with the ARGs added, waits
#                            for its "panel:" line and sets url and token from $out/run/panel.json
#                            (token empty when the monitor has an operators file and no --token)
#   stop_rig                 SIGINT, as Ctrl-C does; SIGKILL after 30 s (returns 1 then)
#   fail MESSAGE             prints it and the end of hil-rig's output, stops the rig, exits 1
#   require_tools PACKAGE    hil-rig, node and the npm PACKAGE in $js are there (sets node)
rig_pid=

stop_rig() {
  [[ -n "$rig_pid" ]] && kill -0 "$rig_pid" 2>/dev/null || return 0
  kill -INT "$rig_pid"
  local deadline=$((SECONDS + 30))
  while kill -0 "$rig_pid" 2>/dev/null; do
    if ((SECONDS >= deadline)); then
      echo "FAIL: hil-rig still runs 30 s after SIGINT: SIGKILL"
      kill -KILL "$rig_pid"
      wait "$rig_pid" 2>/dev/null
      return 1
    fi
    sleep 0.2  # polling a process: bash's wait has no deadline
  done
  wait "$rig_pid" 2>/dev/null
  return 0
}

fail() {
  echo "FAIL: $*"
  if [[ -f "$out/rig.out" ]]; then
    echo "--- hil-rig stdout (last 30 lines)"; tail -n 30 "$out/rig.out"
    echo "--- hil-rig stderr (last 30 lines)"; tail -n 30 "$out/rig.err"
  fi
  stop_rig
  exit 1
}

require_tools() {
  [[ -x "$rig" ]] || fail "hil-rig '$rig' is not an executable"
  node=${HIL_NODE_JS:-node}
  command -v "$node" >/dev/null || fail "node not found: '$node' (install Node.js, or set HIL_NODE_JS)"
  [[ -d "$js/node_modules/$1" ]] || fail "$1 is not installed: npm ci --prefix $js"
}

start_dry_run() {
  local duration=$1 scenario=$out/dry_run.yaml
  shift
  sed "s/^duration_s:.*/duration_s: $duration/" "$here/../../rig/dry_run.yaml" >"$scenario" ||
    fail "cannot copy $here/../../rig/dry_run.yaml"
  [[ $(grep -c "^duration_s: $duration\$" "$scenario") == 1 ]] || fail "no 'duration_s: $duration' line in $scenario"
  "$rig" run "$scenario" --out "$out/run" --domain "$domain" --no-progress "$@" >"$out/rig.out" 2>"$out/rig.err" &
  rig_pid=$!
  local deadline=$((SECONDS + 90))
  until grep -q "^panel: http" "$out/rig.out" 2>/dev/null; do
    kill -0 "$rig_pid" 2>/dev/null || fail "hil-rig ended before it printed the panel's address"
    ((SECONDS < deadline)) || fail "no 'panel:' line from hil-rig within 90 s"
    sleep 0.1  # polling a file that hil-rig writes: there is nothing to block on
  done
  grep "^panel: " "$out/rig.out"
  read -r url token < <("$node" -e '
    const d = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const named = Array.isArray(d.operators) && d.operators.length > 0;
    if (typeof d.url !== "string" || !d.url) process.exit(1);
    if ((typeof d.token !== "string" || !d.token) && !named) process.exit(1);
    console.log(d.url, d.token ?? "");' "$out/run/panel.json" 2>/dev/null) ||
    fail "$out/run/panel.json does not hold a url and a token (or operators)"
  [[ -n "${url:-}" ]] || fail "$out/run/panel.json does not hold a url"
}
