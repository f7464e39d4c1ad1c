#!/usr/bin/env bash
# The swap test's separately built speed controller against a subset of the fault library
# (docs/scenarios.md, "The fault library"; tests/swap/README.md): the same scenarios, the same
# hil-faultbox, the same expected reactions, with pid-speed-controller in the speed_controller
# role. The subset is the faults whose reactions are hil-master's or the plant's (sensor, winch
# hydraulics, cable, lake) and the CAN faults it rides through; what it lacks for the others is
# in tests/swap/README.md.
# Usage: swap_faults.sh HIL_RIG RIG_FILE FAULT_DIR OUT
set -u
rig=$1 rig_file=$2 dir=$3 out=$4
subset=(depth_meter_bias depth_meter_frozen inclinometer_bias pressure_signal_stuck
        leakage supply_pressure current_gust cable_snap can_babble can_bus_load)
rm -rf "$out" && mkdir -p "$out/scenarios"
for s in "${subset[@]}"; do
  cp "$dir/$s.yaml" "$out/scenarios/" || { echo "FAIL: no $dir/$s.yaml"; exit 1; }
done
# One at a time, as swap_pid_speed_controller runs (RUN_SERIAL).
"$rig" test "$out/scenarios" --rig "$rig_file" --out "$out/runs" --jobs 1
