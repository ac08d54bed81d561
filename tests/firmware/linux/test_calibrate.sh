#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw zero and monitor against the drive emulators over the unix: link:
# MIT: the drive's zero command makes a foot at 5 deg read 0 (and monitor in
# the same emulator shows 0), a stale zero_deg in the file is reset to 0;
# CiA 402: the present reading goes into transmission.zero_deg, signed, and
# monitor reads 0 with that file; the joint is never driven (monitor's
# angle stays near where the foot was: a free joint drifts slowly, within 1 deg here).
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
emu_pid=
trap '[ -n "$emu_pid" ] && kill $emu_pid 2>/dev/null; rm -rf "$tmp"' EXIT

relaxed() { # FILE: a busy host's freshness limits, signed
    sed -i -e '/^# crc32:/d' -e 's/max_driver_age_cycles: 2/max_driver_age_cycles: 100/' \
        -e 's/max_load_age_cycles: 5/max_load_age_cycles: 100/' "$1"
    build/ankle-fw config sign "$1" >/dev/null || fail "could not sign $1"
}
start_emu() { # PROGRAM ARGS...
    build/"$1" --can "unix:$tmp/bus" --duration 20 --realtime --joint free "${@:2}" >"$tmp/emu.out" 2>&1 &
    emu_pid=$!
}
stop_emu() { kill $emu_pid 2>/dev/null; wait $emu_pid 2>/dev/null; emu_pid=; }
last_angle() { grep '^monitor: [0-9]' "$1" | tail -n 1 | cut -d' ' -f3; }

# MIT
build/ankle-fw config default >"$tmp/mit.yaml"
sed -i 's/^  zero_deg: 0$/  zero_deg: 12/' "$tmp/mit.yaml"
relaxed "$tmp/mit.yaml"
start_emu ankle-mitemu --angle 5
build/ankle-fw zero --config "$tmp/mit.yaml" --can "unix:$tmp/bus" >"$tmp/zero" 2>&1
rc=$?
cat "$tmp/zero"
[ $rc -eq 0 ] || fail "MIT zero: exit $rc"
grep -Eq "^zero: before: joint angle \+3\.[45][0-9] deg" "$tmp/zero" || fail "MIT zero: before (5 deg - 12 deg / 8: zero_deg is at the drive)"
grep -q "^zero: transmission.zero_deg 0 written to" "$tmp/zero" || fail "MIT zero: the stale zero_deg stayed"
grep -Eq "^zero: after: joint angle [+-]0.0[0-9] deg .*: PASS" "$tmp/zero" || fail "MIT zero: after"
build/ankle-fw config check "$tmp/mit.yaml" >/dev/null || fail "MIT zero: the file does not check"
grep -q "^  zero_deg: 0$" "$tmp/mit.yaml" || fail "MIT zero: zero_deg not 0 in the file"
build/ankle-fw monitor --config "$tmp/mit.yaml" --can "unix:$tmp/bus" --duration 1 >"$tmp/mon" 2>&1 ||
    fail "MIT monitor: $(cat "$tmp/mon")"
[ "$(grep -c '^monitor: [0-9]' "$tmp/mon")" -eq 10 ] || fail "MIT monitor: not 10 lines in 1 s"
a=$(last_angle "$tmp/mon")
awk -v a="$a" 'BEGIN { exit !(a > -1 && a < 1) }' || fail "MIT monitor: angle $a after the zero"
stop_emu

# CiA 402: the zero goes into the file
cp firmware/linux/device-epos4.yaml "$tmp/c4.yaml"
relaxed "$tmp/c4.yaml"
start_emu ankle-cia402emu --angle -3
build/ankle-fw zero --can "unix:$tmp/bus" --config "$tmp/c4.yaml" >"$tmp/zero" 2>&1
rc=$?
cat "$tmp/zero"
[ $rc -eq 0 ] || fail "CiA 402 zero: exit $rc"
grep -Eq "^zero: before: joint angle -(3\.0|2\.9)[0-9] deg" "$tmp/zero" || fail "CiA 402 zero: before"
grep -Eq "^zero: transmission.zero_deg -(300\.0|299\.9)[0-9]* written to" "$tmp/zero" || fail "CiA 402 zero: zero_deg (-3 deg x 100)"
build/ankle-fw monitor --config "$tmp/c4.yaml" --can "unix:$tmp/bus" --duration 1 >"$tmp/mon" 2>&1 ||
    fail "CiA 402 monitor: $(cat "$tmp/mon")"
a=$(last_angle "$tmp/mon")
awk -v a="$a" 'BEGIN { exit !(a > -1 && a < 1) }' || fail "CiA 402 monitor: angle $a with the new zero"
stop_emu
build/ankle-fw zero --can "unix:$tmp/none" --config firmware/linux/device-epos4.yaml --duration 1 2>"$tmp/err" &&
    fail "zero took --duration"
grep -q "does not apply" "$tmp/err" || fail "zero --duration: $(cat "$tmp/err")"
echo "test_calibrate: ok"
