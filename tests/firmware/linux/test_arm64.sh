#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# The arm64 build of ankle-fw and ankle-mitemu (make ARCH=arm64, Debian's
# cross compiler and multiarch libyaml) run under qemu-aarch64 against each
# other over the unix: link: the arm64 firmware reaches ACTIVE and stops with
# the drive's exit command. qemu-user runs on the host's clock, and under
# `make check` with the other core loaded two runs saw the link silent for
# more than 200 ms; so the device configuration gives this run the
# tolerances of an overloaded machine (frames up to 1000 cycles old at
# 500 Hz, 2 s; up to 100 periods between ticks). What it tests is the arm64
# build; the freshness checks are tested in lockstep elsewhere. Checked
# strictly: no fault. On a failure it prints the longest silence of each
# direction of the link from the frame log.
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; rm -rf "$tmp"' EXIT

make -s ARCH=arm64 build-arm64/ankle-fw build-arm64/ankle-mitemu >"$tmp/make.log" 2>&1 ||
    fail "the arm64 build: $(tail -n 20 "$tmp/make.log")"
file build-arm64/ankle-fw | grep -q 'ARM aarch64' || fail "build-arm64/ankle-fw is not arm64"
file build/ankle-fw | grep -q 'x86-64' || fail "the cross build touched build/ankle-fw"

# a loaded host's tolerances, signed with the host's ankle-fw
build/ankle-fw config default |
    sed -e '/^# crc32:/d' -e 's/^name: .*/name: "qemu-user"/' -e 's/rate_hz: 1000/rate_hz: 500/' \
        -e 's/max_driver_age_cycles: 2/max_driver_age_cycles: 1000/' \
        -e 's/max_load_age_cycles: 5/max_load_age_cycles: 1000/' \
        -e 's/max_dt_periods: 5/max_dt_periods: 100/' \
        -e 's/calibrate_timeout_s: 2/calibrate_timeout_s: 10/' >"$tmp/dev.yaml"
build/ankle-fw config sign "$tmp/dev.yaml" >/dev/null || fail "could not sign the test configuration"

qemu-aarch64 build-arm64/ankle-mitemu --can "unix:$tmp/bus" --duration 30 >"$tmp/emu.out" &
pids+=($!)
sleep 0.5
qemu-aarch64 build-arm64/ankle-fw --config "$tmp/dev.yaml" --can "unix:$tmp/bus" \
    --profile profiles/pow.yaml --activate --duration 3 --log "$tmp/fw.log" \
    >"$tmp/fw.out" 2>"$tmp/fw.err"
rc=$?
cat "$tmp/fw.out" "$tmp/fw.err"
gaps() { # the longest silence between frames to the drive (001) and from it (000), in the log
    awk '{t = substr($1, 2, length($1) - 2) + 0; split($3, f, "#"); id = f[1]
          if (id in last && t - last[id] > gap[id]) { gap[id] = t - last[id]; at[id] = t }
          last[id] = t}
         END {for (id in gap) printf "  ID %s: longest gap %.1f ms, ending at %.3f s\n", id, 1000 * gap[id], at[id]}' \
        "$tmp/fw.log" >&2
    sed 's/^/  emulator: /' "$tmp/emu.out" >&2
}
[ $rc -eq 0 ] || { gaps; fail "the arm64 firmware exited $rc"; }
grep -q "STANDBY -> ACTIVE" "$tmp/fw.err" || fail "the arm64 firmware never became ACTIVE"
grep -q "faults seen: none" "$tmp/fw.out" || { gaps; fail "a fault latched"; }
grep -q "cycles at 500 Hz" "$tmp/fw.out" || fail "not the configured rate"
tail -n 1 "$tmp/fw.log" | grep -q ' 001#FFFFFFFFFFFFFFFD$' || fail "the last frame is not the exit command"
echo "test_arm64: ok ($(grep -c ' 001#' "$tmp/fw.log") frames to the drive from the arm64 firmware)"
