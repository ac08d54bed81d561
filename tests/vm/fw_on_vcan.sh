#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the SocketCAN VM (tools/vm/socketcan-vm.sh): ankle-fw at 1 kHz on
# vcan0 against the drive emulator process. The VM runs with -icount, so
# guest time follows the guest's instruction count, not the host's speed:
# a loaded host makes the run slower, never late. Every check is strict.
fail() { echo "VMTEST FAIL ankle-fw-on-vcan0: $*"; exit 1; }

ankle-mitemu --realtime --can vcan0 --duration 6 >/tmp/emu.out &
ankle-fw --can vcan0 --profile /data/pow.yaml --activate --duration 3 --log /tmp/fw.log \
    --telemetry /tmp/fw.csv >/tmp/fw.out 2>/tmp/fw.err
rc=$?
wait
cat /tmp/fw.out /tmp/fw.err /tmp/emu.out
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "faults seen: none" /tmp/fw.out || fail "a fault latched"
grep -q "deadline misses 0," /tmp/fw.out || fail "deadline misses"
grep -q "STANDBY -> ACTIVE" /tmp/fw.err || fail "never ACTIVE"
grep -q "ACTIVE -> STANDBY" /tmp/fw.err || fail "no damping before the stop"
n=$(grep -c " 001#" /tmp/fw.log)
# 3 s at 1 kHz from the first tick, the 100 ms of damping, the exit command
[ "$n" -ge 3050 ] && [ "$n" -le 3110 ] || fail "$n frames to the drive (expected 3050..3110)"
tail -n 1 /tmp/fw.log | grep -q " 001#FFFFFFFFFFFFFFFD$" || fail "the last frame is not the exit command"
disorder=$(awk '{ t = substr($1, 2, length($1) - 2) + 0; if (n++ && t < p) bad++; p = t }
               END { print bad + 0 }' /tmp/fw.log)
[ "$disorder" -eq 0 ] || fail "$disorder log lines earlier than the line before"
# telemetry: one row per cycle, in time order, ACTIVE rows with torque commanded
cycles=$(sed -n 's/^ankle-fw: \([0-9]*\) cycles at.*/\1/p' /tmp/fw.out)
rows=$(($(wc -l </tmp/fw.csv) - 2))
[ "$rows" -eq "$cycles" ] || fail "telemetry: $rows rows for $cycles cycles"
head -n 2 /tmp/fw.csv | tail -n 1 | grep -q '^t_s,cycle,state,phase_pct,' || fail "telemetry header"
active=$(grep -c ',ACTIVE,' /tmp/fw.csv)
[ "$active" -gt 2500 ] || fail "telemetry: only $active ACTIVE rows"
echo "VMTEST PASS ankle-fw-on-vcan0 ($n frames to the drive, $rows telemetry rows, exit $rc)"


# The drive powered after the host: the enter command is repeated until it answers.
ankle-fw --can vcan0 --profile /data/pow.yaml --activate --duration 2 >/tmp/late.out 2>/tmp/late.err &
fw=$!
sleep 0.5
ankle-mitemu --realtime --can vcan0 --duration 4 >/tmp/late.emu &
wait $fw
rc=$?
wait
cat /tmp/late.out /tmp/late.err
[ $rc -eq 0 ] || fail "drive started late: exit status $rc"
grep -q "STANDBY -> ACTIVE" /tmp/late.err || fail "drive started late: never ACTIVE"
echo "VMTEST PASS ankle-fw-drive-started-late"

# A wrong motor ID: bring-up ends in a named fault with what was heard, exit 4.
ankle-mitemu --realtime --can vcan0 --id 1 --duration 5 >/tmp/wrong.emu &
timeout 10 ankle-fw --can vcan0 --profile /data/pow.yaml --id 2 --activate >/tmp/wrong.out 2>/tmp/wrong.err
rc=$?
kill %1 2>/dev/null
wait
cat /tmp/wrong.out /tmp/wrong.err
[ $rc -eq 4 ] || fail "wrong motor ID: exit status $rc, expected 4"
grep -q "bring-up failed: no reply from the drive (MIT ak80-9, motor ID 2" /tmp/wrong.err ||
    fail "wrong motor ID: no bring-up message"
grep -q "CALIBRATE -> FAULT.* bringup" /tmp/wrong.err || fail "wrong motor ID: no FAULT"
echo "VMTEST PASS ankle-fw-wrong-motor-id"
