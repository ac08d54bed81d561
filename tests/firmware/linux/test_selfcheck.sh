#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw selfcheck against ankle-mitemu over the unix: link: it passes on
# a healthy free ankle, and each fault it is there to catch fails its own
# line with exit status 5: a wrong motor ID, an encoder counting against the
# torque (positive feedback), a loaded load cell, a foot on the ground. --tare
# takes an offset into the configuration file, re-signed, and refuses a load
# of a standing person.
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
emu_pid=
trap '[ -n "$emu_pid" ] && kill $emu_pid 2>/dev/null; rm -rf "$tmp"' EXIT

# A busy host's tolerances (the strict defaults are checked in the icount VM,
# tests/vm/fw_selfcheck.sh): the items are under test here, not the host's timing.
build/ankle-fw config default |
    sed -e '/^# crc32:/d' -e 's/^name: .*/name: "busy host"/' \
        -e 's/max_driver_age_cycles: 2/max_driver_age_cycles: 100/' \
        -e 's/max_load_age_cycles: 5/max_load_age_cycles: 100/' >"$tmp/host.yaml"
build/ankle-fw config sign "$tmp/host.yaml" >/dev/null || fail "could not sign the test configuration"

# selfcheck NAME "emulator options" "selfcheck options": output in $tmp/NAME, status in $rc
selfcheck() {
    local sock=$tmp/$1.sock
    # shellcheck disable=SC2086
    build/${emu:-ankle-mitemu} --can "unix:$sock" --duration 10 --realtime $2 >"$tmp/$1.emu" 2>&1 &
    emu_pid=$!
    # shellcheck disable=SC2086
    build/ankle-fw selfcheck --can "unix:$sock" ${3:---config $tmp/host.yaml} >"$tmp/$1" 2>&1
    rc=$?
    kill $emu_pid 2>/dev/null
    wait $emu_pid 2>/dev/null
    emu_pid=
}
# expect NAME STATUS ITEM VERDICT [TEXT]
expect() {
    [ "$rc" -eq "$2" ] || fail "$1: exit $rc, expected $2: $(cat "$tmp/$1")"
    grep -Eq "^selfcheck: $3 +$4  .*${5:-}" "$tmp/$1" || fail "$1: no '$3 $4 ${5:-}' line: $(cat "$tmp/$1")"
}

selfcheck healthy "--joint free" ""
expect healthy 0 direction PASS "plantarflexion"
[ "$(grep -c ' PASS  ' "$tmp/healthy")" -eq 6 ] || fail "healthy: not 6 items: $(cat "$tmp/healthy")"
tail -n 1 "$tmp/healthy" | grep -q "^selfcheck: PASS (6 of 6 passed)$" || fail "healthy: summary"

selfcheck wrong_id "--joint free --id 3" ""
expect wrong_id 5 drive FAIL "no reply from the drive \(MIT ak80-9, motor ID 1.*heard [0-9]+ frames from the load cell"
grep -q "direction" "$tmp/wrong_id" && fail "wrong_id: pushed a drive that never answered"

selfcheck reversed "--joint free --reversed" ""
expect reversed 5 direction FAIL "the encoder counts against the torque"

selfcheck loaded "--joint free --load 300" ""
expect loaded 5 "load cell" FAIL "(299\.[0-9]|300\.[0-9]) N unloaded"

selfcheck grounded "--joint stiff --load 0" ""
expect grounded 5 direction FAIL "did not move"

# --tare: an offset (here 40 N) goes into the file, signed, and the next run passes on it
cp "$tmp/host.yaml" "$tmp/dev.yaml"
selfcheck tare "--joint free --load 40" "--tare --config $tmp/dev.yaml"
expect tare 0 "load cell" PASS
grep -q "selfcheck: tare: loadcell.offset_counts [0-9-]* written to $tmp/dev.yaml" "$tmp/tare" ||
    fail "tare: $(cat "$tmp/tare")"
build/ankle-fw config check "$tmp/dev.yaml" >/dev/null || fail "the tared file does not check"
grep -q "offset_counts: 0$" "$tmp/dev.yaml" && fail "tare left offset_counts at 0"
selfcheck after_tare "--joint free --load 40" "--config $tmp/dev.yaml"
expect after_tare 0 "load cell" PASS

cp "$tmp/dev.yaml" "$tmp/keep.yaml"
selfcheck standing "--joint free --load 700" "--tare --config $tmp/dev.yaml"
grep -Eq "tare refused: 6[0-9]{2}\.[0-9] N is more than 0.5 body weights" "$tmp/standing" ||
    fail "standing: $(cat "$tmp/standing")"
[ "$rc" -eq 5 ] || fail "standing: exit $rc"
cmp -s "$tmp/dev.yaml" "$tmp/keep.yaml" || fail "a refused tare changed the file"
# a CiA 402 drive (the EPOS4 configuration, busy-host limits): healthy, then reversed
sed -e '/^# crc32:/d' -e 's/max_driver_age_cycles: 2/max_driver_age_cycles: 100/' \
    -e 's/max_load_age_cycles: 5/max_load_age_cycles: 100/' firmware/linux/device-epos4.yaml >"$tmp/c4.yaml"
build/ankle-fw config sign "$tmp/c4.yaml" >/dev/null || fail "could not sign the CiA 402 configuration"
emu=ankle-cia402emu selfcheck c4_healthy "--joint free" "--config $tmp/c4.yaml"
expect c4_healthy 0 temperature PASS "0 EMCY heard"
expect c4_healthy 0 drive PASS "CiA 402 node 1 answered"
emu=ankle-cia402emu selfcheck c4_reversed "--joint free --reversed" "--config $tmp/c4.yaml"
expect c4_reversed 5 direction FAIL "the encoder counts against the torque"
echo "selfcheck: pass, wrong ID, reversed encoder, loaded, grounded, tare, CiA 402: ok"
