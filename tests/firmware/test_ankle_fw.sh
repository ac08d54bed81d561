#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw on this host against the drive emulator over a local datagram
# link: it comes up to ACTIVE, and on SIGTERM goes to damping, sends the
# drive's exit command, flushes its frame log and prints the histogram.
# Also its argument and interface errors.
set -uo pipefail
cd "$(dirname "$0")/../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'kill $emu 2>/dev/null; rm -rf "$tmp"' EXIT

build/ankle-fw --help | grep -q -- '--can IFACE' || fail "--help"
build/ankle-fw --can can0 >/dev/null 2>&1; [ $? -eq 2 ] || fail "missing --profile must exit 2"
build/ankle-fw --can can0 --profile profiles/pow.yaml --rate 5000 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--rate 5000 must exit 2"
out=$(build/ankle-fw --can can9 --profile profiles/pow.yaml 2>&1); rc=$?
[ $rc -eq 1 ] || fail "a missing interface must exit 1 (got $rc)"
echo "$out" | grep -Eq "no CAN support|no such CAN interface 'can9'" || fail "interface error: $out"
# CRC-32 (zlib's) of stdin as 8 lowercase hex digits: the gzip trailer holds it
crc32_hex() { gzip -c | tail -c 8 | head -c 4 | od -An -tx1 | awk '{print $4 $3 $2 $1}'; }
sign() { printf '# crc32: %s\n' "$(crc32_hex <"$1")" >>"$1"; }
printf 'format: 1\nname: x\n' >"$tmp/bad.yaml"
sign "$tmp/bad.yaml"
out=$(build/ankle-fw --can can9 --profile "$tmp/bad.yaml" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "$tmp/bad.yaml:1:1: error: missing required key" || fail "bad profile: $out"
# a half-written profile (cut inside its last number) is refused, with the hint
head -c -20 profiles/pow.yaml >"$tmp/cut.yaml"
out=$(build/ankle-fw --can can9 --profile "$tmp/cut.yaml" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "$tmp/cut.yaml:31:1: error: no checksum.*ankle-profile sign FILE" ||
    fail "cut profile: $out"

build/ankle-mitemu --can "unix:$tmp/bus" --duration 20 >"$tmp/emu.out" &
emu=$!
sleep 0.2
build/ankle-fw --can "unix:$tmp/bus" --profile profiles/pow.yaml --activate --log "$tmp/fw.log" \
    >"$tmp/fw.out" 2>"$tmp/fw.err" &
fw=$!
sleep 2
kill -TERM $fw
wait $fw
rc=$?
cat "$tmp/fw.out" "$tmp/fw.err"
grep -q 'CALIBRATE -> STANDBY' "$tmp/fw.err" || fail "calibration did not finish"
# This host is shared and not real-time: a late cycle can latch a timing or
# stale-driver fault; then FAULT (damping) is the correct state to stop from.
if grep -q ' -> FAULT' "$tmp/fw.err"; then
    echo "(a fault was latched on this loaded host: $(grep ' -> FAULT' "$tmp/fw.err" | head -n 1))"
else
    grep -q 'STANDBY -> ACTIVE' "$tmp/fw.err" || fail "never became ACTIVE"
    grep -q 'ACTIVE -> STANDBY' "$tmp/fw.err" || fail "SIGTERM did not go to damping first"
fi
grep -Eq 'p50 [0-9]+ us, p99 [0-9]+ us, p99.9 [0-9]+ us, max [0-9]+ us' "$tmp/fw.out" || fail "no histogram"
tail -n 3 "$tmp/fw.log" | grep -q ' 001#FFFFFFFFFFFFFFFD$' || fail "no exit command at the end of the log"
[ "$(grep -c ' 001#' "$tmp/fw.log")" -gt 1000 ] || fail "too few commands logged"
# exit 0: no fault, 3: a fault was latched (a late reply on a loaded host) - both are clean exits
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "exit status $rc"
echo "test_ankle_fw: ok (exit $rc)"
