#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the SocketCAN VM (tools/vm/socketcan-vm.sh, -icount): ankle-fw with
# the EPOS4 device configuration (CiA 402, CST) on vcan0 against the CiA 402
# drive emulator process, every check strict: the mode download confirmed,
# NMT start, the controlword sequence, RPDO1 + SYNC every cycle, both
# heartbeats; a drive powered after the host still comes up; an EMCY from
# the drive latches a fault named in the summary with its code.
fail() { echo "VMTEST FAIL ankle-fw-cia402: $*"; exit 1; }
cfg=/data/device-epos4.yaml

ankle-cia402emu --realtime --can vcan0 --duration 6 >/tmp/c4.emu &
ankle-fw --config $cfg --can vcan0 --profile /data/pow.yaml --activate --duration 3 \
    --log /tmp/c4.log >/tmp/c4.out 2>/tmp/c4.err
rc=$?
wait
cat /tmp/c4.out /tmp/c4.err /tmp/c4.emu
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "faults seen: none" /tmp/c4.out || fail "a fault latched"
grep -q "STANDBY -> ACTIVE" /tmp/c4.err || fail "never ACTIVE"
grep -q "the driver: mode download confirmed (1 sent, last abort 0x00000000), 1 NMT starts, NMT state 5, heartbeat seen" /tmp/c4.out ||
    fail "the driver's counters"
grep -q "foreign 0)" /tmp/c4.out || fail "frames of this drive counted as foreign"
# the bring-up on the wire, in order: SDO 0x6060 = 10, its confirmation, NMT start, 0x0006, 0x0007, 0x000F
seq=$(awk '$3 ~ /^(601|581|000)#/ || $3 ~ /^201#(06|07|0F)00/ { split($3, a, "#"); print a[1] "#" substr(a[2], 1, 4) }' /tmp/c4.log |
      uniq | head -n 6 | tr '\n' ' ')
[ "$seq" = "601#2F60 581#6060 000#0101 201#0600 201#0700 201#0F00 " ] || fail "bring-up sequence: $seq"
rpdo=$(grep -c " 201#" /tmp/c4.log)
sync=$(grep -c " 080#$" /tmp/c4.log)
[ "$rpdo" -ge 3000 ] && [ "$sync" -ge 3000 ] || fail "$rpdo RPDO1 and $sync SYNC in 3 s"
hb=$(grep -c " 77F#05$" /tmp/c4.log)
[ "$hb" -ge 29 ] && [ "$hb" -le 33 ] || fail "$hb host heartbeats in 3.1 s (every 100 ms)"
tail -n 3 /tmp/c4.log | grep -q " 201#0200" || fail "no quick stop at the end"
echo "VMTEST PASS ankle-fw-cia402 ($rpdo cycles, $hb heartbeats)"

# The drive powered 0.5 s after the host: the mode download is repeated until it answers.
ankle-fw --config $cfg --can vcan0 --profile /data/pow.yaml --activate --duration 2 >/tmp/c4l.out 2>/tmp/c4l.err &
fw=$!
sleep 0.5
ankle-cia402emu --realtime --can vcan0 --duration 4 >/tmp/c4l.emu &
wait $fw
rc=$?
wait
cat /tmp/c4l.out /tmp/c4l.err
[ $rc -eq 0 ] || fail "drive started late: exit status $rc"
grep -q "STANDBY -> ACTIVE" /tmp/c4l.err || fail "drive started late: never ACTIVE"
grep -Eq "mode download confirmed \(([5-9]|1[0-9]) sent" /tmp/c4l.out || fail "drive started late: the download was not repeated"
echo "VMTEST PASS ankle-fw-cia402-drive-started-late"

# An EMCY: the fault latches (driver_error) and the summary names the code.
ankle-cia402emu --realtime --can vcan0 --duration 6 --emcy-after 1.5 >/tmp/c4e.emu &
ankle-fw --config $cfg --can vcan0 --profile /data/pow.yaml --activate --duration 3 \
    --log /tmp/c4e.log --telemetry /tmp/c4e.csv >/tmp/c4e.out 2>/tmp/c4e.err
rc=$?
wait
cat /tmp/c4e.out /tmp/c4e.err
[ $rc -eq 3 ] || fail "EMCY: exit status $rc, expected 3"
grep -q "ACTIVE -> FAULT driver_error" /tmp/c4e.err || fail "EMCY: no driver_error fault"
grep -q "1 EMCY (last 0x1000)" /tmp/c4e.out || fail "EMCY: not in the summary"
grep -q " 081#0010" /tmp/c4e.log || fail "EMCY: no EMCY frame in the log"
echo "VMTEST PASS ankle-fw-cia402-emcy"
