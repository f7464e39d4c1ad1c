# Shared by the system tests' scripts (sourced): waits on what a running hil-rig writes.

# wait_for_dive PID FILE SECONDS: waits until hil-rig (PID) writes to FILE that the dive's start
# was accepted; calls the script's `fail` if hil-rig ends first or SECONDS pass.
wait_for_dive() {
  local pid=$1 file=$2 deadline=$((SECONDS + $3))
  until grep -q "start at t = .*: accepted" "$file" 2>/dev/null; do
    kill -0 "$pid" 2>/dev/null || fail "hil-rig ended before the dive started"
    ((SECONDS < deadline)) || fail "the dive did not start within $3 s"
    sleep 0.1  # polling a file that hil-rig writes: there is nothing to block on
  done
}
