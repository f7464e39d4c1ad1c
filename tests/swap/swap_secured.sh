#!/usr/bin/env bash
# The swapped-in speed controller with DDS Security (docs/operating.md, "DDS Security"): built
# without a line of the rig's security code, it gets the speed_controller identity's profile
# through its own --dds-xml and passes SCENARIO with every other node secured.
# Usage: swap_secured.sh HIL_RIG SWAP_RIG SCENARIO OUT
set -u
rig=$1 swap_rig=$2 scenario=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do [[ -f $f ]] && { echo "--- $f"; tail -20 "$f"; }; done; exit 1; }
"$rig" pki init "$out/pki" >"$out/pki.out" 2>&1 || fail "hil-rig pki init failed"
sed -e 's|--dds-xml, "[^"]*"|--dds-xml, "{dds_profile}"|' \
  -e "s|^  profile: loopback .*|  profile: loopback\n  security: $out/pki|" "$swap_rig" >"$out/rig.yaml"
grep -q -- '--dds-xml, "{dds_profile}"' "$out/rig.yaml" || fail "the swap rig file has no --dds-xml to secure"
grep -q "security: $out/pki" "$out/rig.yaml" || fail "could not put dds.security in the swap rig file"
"$rig" run "$scenario" --rig "$out/rig.yaml" --out "$out/run" --no-progress >"$out/run.out" 2>"$out/run.err" ||
  fail "the swapped-in controller did not pass secured"
grep -q "<IdentityCertificate>file:$out/pki/speed_controller/cert.pem" "$out/run/dds/speed_controller.xml" ||
  fail "the swapped-in controller's profile is not the speed_controller identity's"
echo "PASS: $(grep -E '^[a-z0-9_-]+: PASSED' "$out/run.out") with the swapped-in controller secured"
