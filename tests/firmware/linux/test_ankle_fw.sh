#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw on this host against the drive emulator over a local datagram
# link (unix:): argument and interface errors, and what a hung file system
# must not do to the control loop. A shim (tests/firmware/linux/slow_open.c,
# LD_PRELOAD) makes opening the profile take seconds, as a hung NFS or FUSE
# mount would. The verdicts use margins of several hundred milliseconds
# against stalls of seconds, so a loaded host does not change them; the
# strict timing checks run in the icount VM (tests/vm/).
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
shim=build/tests/firmware/linux/slow_open.so
[ -f "$shim" ] || fail "$shim not built"
tmp=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; rm -rf "$tmp"' EXIT

# ---- plain make builds the programs -----------------------------------------
goal=$(make -qp 2>/dev/null | awk -F' := ' '/^.DEFAULT_GOAL/ { print $2; exit }')
[ "$goal" = all ] || fail "plain make builds '$goal', not the programs"

# ---- usage and set-up errors ---------------------------------------------
build/ankle-fw --help | grep -q -- '--can IFACE' || fail "--help"
build/ankle-fw --can can0 >/dev/null 2>&1; [ $? -eq 2 ] || fail "missing --profile must exit 2"
build/ankle-fw --can can0 --profile profiles/pow.yaml --rate 5000 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--rate 5000 must exit 2"
build/ankle-fw --can can0 --profile profiles/pow.yaml --id 0 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--id equal to --reply-id must exit 2"
out=$(build/ankle-fw --can can9 --profile profiles/pow.yaml 2>&1); rc=$?
[ $rc -eq 1 ] || fail "a missing interface must exit 1 (got $rc)"
echo "$out" | grep -Eq "no CAN support|no such CAN interface 'can9'" || fail "interface error: $out"
# CRC-32 (zlib's) of stdin as 8 lowercase hex digits: the gzip trailer holds it
crc32_hex() { gzip -c | tail -c 8 | head -c 4 | od -An -tx1 | awk '{print $4 $3 $2 $1}'; }
sign() { printf '# crc32: %s\n' "$(crc32_hex <"$1")" >>"$1"; }
printf 'format: 1\nname: x\n' >"$tmp/bad.yaml"
sign "$tmp/bad.yaml"
out=$(build/ankle-fw --can can9 --profile "$tmp/bad.yaml" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "$tmp/bad.yaml:.*: error: " || fail "bad profile: $out"
# behind 9:1 an AK80-9 reports at most 5.6 rad/s at the joint: the 6 rad/s limit could never trigger
out=$(build/ankle-fw --can "unix:$tmp/nobody" --profile profiles/pow.yaml --ratio 9 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "velocity limit 6 rad/s is not inside" || fail "--ratio 9: $rc $out"
# a half-written profile (cut inside its last number) is refused, with the hint
head -c -20 profiles/pow.yaml >"$tmp/cut.yaml"
out=$(build/ankle-fw --can can9 --profile "$tmp/cut.yaml" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "$tmp/cut.yaml:31:1: error: no checksum.*ankle-profile sign FILE" ||
    fail "cut profile: $out"

now_s() { date +%s.%N; }
start_emulator() { # $1: bus path
    build/ankle-mitemu --can "unix:$1" --duration 30 >"$1.emu" &
    pids+=($!)
    sleep 0.2
}
# Largest gap in seconds between consecutive frames to the drive (ID 001) in a log.
max_command_gap() {
    awk '/ 001#/ { t = substr($1, 2, length($1) - 2) + 0; if (n++ && t - p > g) g = t - p; p = t }
         END { printf "%.3f\n", g }' "$1"
}

# ---- a SIGHUP during start-up is a reload request, not death -------------
cp profiles/pow.yaml "$tmp/slow-startup.yaml"
start_emulator "$tmp/bus1"
LD_PRELOAD=$shim SLOW_OPEN_MATCH=slow-startup SLOW_OPEN_MS=1500 SLOW_OPEN_COUNT=1 \
    build/ankle-fw --can "unix:$tmp/bus1" --profile "$tmp/slow-startup.yaml" --activate \
    >"$tmp/s.out" 2>"$tmp/s.err" &
fw=$!
pids+=($fw)
sleep 0.5
kill -HUP $fw
sleep 2.5
kill -0 $fw 2>/dev/null || { wait $fw; fail "SIGHUP during start-up killed ankle-fw (status $?)"; }
kill -TERM $fw
wait $fw
grep -q 'staged' "$tmp/s.err" || fail "the early SIGHUP was not handled as a reload: $(cat "$tmp/s.err")"
grep -q 'cycles at 1000 Hz' "$tmp/s.out" || fail "no summary after the early SIGHUP"

# ---- a reload on a hung file system never stalls the tick -----------------
cp profiles/pow.yaml "$tmp/hung.yaml"
start_emulator "$tmp/bus2"
LD_PRELOAD=$shim SLOW_OPEN_MATCH=hung SLOW_OPEN_MS=5000 SLOW_OPEN_AFTER_MS=800 \
    build/ankle-fw --can "unix:$tmp/bus2" --profile "$tmp/hung.yaml" --activate \
    --log "$tmp/hung.log" >"$tmp/h.out" 2>"$tmp/h.err" &
fw=$!
pids+=($fw)
sleep 1.2
kill -HUP $fw # the loader now waits 5 s in open()
sleep 2.5
t0=$(now_s)
kill -TERM $fw
wait $fw
t1=$(now_s)
cat "$tmp/h.out" "$tmp/h.err"
stop_s=$(echo "$t1 - $t0" | bc)
gap=$(max_command_gap "$tmp/hung.log")
echo "hung reload: largest gap between commands ${gap} s, SIGTERM to exit ${stop_s} s"
[ "$(echo "$gap < 0.5" | bc)" -eq 1 ] || fail "the tick stalled for ${gap} s during a hung reload"
[ "$(echo "$stop_s < 1.5" | bc)" -eq 1 ] || fail "SIGTERM took ${stop_s} s during a hung reload"
grep -q 'warning: the profile load has been running' "$tmp/h.err" || fail "no slow-load warning"
grep -q 'ACTIVE -> STANDBY' "$tmp/h.err" || grep -q ' -> FAULT' "$tmp/h.err" \
    || fail "no damping before the stop"
tail -n 1 "$tmp/hung.log" | grep -q ' 001#FFFFFFFFFFFFFFFD$' || fail "the last frame is not the exit command"
# the log is stamped with wall-clock time: the exit command went out after the SIGTERM
t_exit=$(tail -n 1 "$tmp/hung.log" | awk '{ print substr($1, 2, length($1) - 2) }')
[ "$(echo "$t_exit > $t0" | bc)" -eq 1 ] || fail "exit command at $t_exit, before the SIGTERM at $t0"
grep -q "active profile 'POW'" "$tmp/h.out" || fail "the active profile changed"
disorder=$(awk '{ t = substr($1, 2, length($1) - 2) + 0; if (n++ && t < p) bad++; p = t }
               END { print bad + 0 }' "$tmp/hung.log")
[ "$disorder" -eq 0 ] || fail "frame log out of time order: $disorder lines"
echo "test_ankle_fw: ok"
