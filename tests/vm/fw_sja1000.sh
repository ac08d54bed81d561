#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the SocketCAN VM with two emulated SJA1000 cards (VM_KVASER=1,
# can0 and can1 on one QEMU CAN bus at 1 Mbit/s, -icount): ankle-fw on can0
# against the drive emulator on can1, through real controller drivers (the
# kernel's transmit queue, echo, controller state, error frames). It reaches
# ACTIVE and walks the emulator's stride-like load (heel strikes, walking),
# with no fault; its counters and the controller's go to the note.
fail() { echo "VMTEST FAIL ankle-fw-sja1000: $*"; exit 1; }

ankle-mitemu --realtime --can can1 --duration 10 >/tmp/sja.emu &
t0=$(cut -d' ' -f1 /proc/uptime)
ankle-fw --can can0 --profile /data/pow.yaml --activate --duration 7 --log /tmp/sja.log \
    --telemetry /tmp/sja.csv >/tmp/sja.out 2>/tmp/sja.err
rc=$?
wait
cat /tmp/sja.out /tmp/sja.err /tmp/sja.emu
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "faults seen: none" /tmp/sja.out || fail "a fault latched"
grep -q "STANDBY -> ACTIVE" /tmp/sja.err || fail "never ACTIVE"
# walking: heel strikes detected from the load cell's frames, then walking rows
strikes=$(awk -F, 'NR > 2 && $6 == 1' /tmp/sja.csv | wc -l)
walking=$(awk -F, 'NR > 2 && $5 == 1 && $3 == "ACTIVE"' /tmp/sja.csv | wc -l)
[ "$strikes" -ge 4 ] || fail "$strikes heel strikes in 7 s of 1.1 s strides"
[ "$walking" -ge 2000 ] || fail "only $walking walking ACTIVE cycles"
grep -q "error frames 0:" /tmp/sja.out || echo "VMTEST NOTE sja1000: error frames seen (tolerated, no fault)"
n=$(grep -c " can0  *001#\| can0 001#" /tmp/sja.log)
[ "$n" -ge 7000 ] || fail "$n commands to the drive in 7 s at 1 kHz"
t_active=$(awk -F, 'NR > 2 && $3 == "ACTIVE" { print $1; exit }' /tmp/sja.csv)
echo "VMTEST NOTE sja1000: kernel start to ankle-fw start ${t0} s, to ACTIVE $(echo "$t0 $t_active" | awk '{ printf "%.2f", $1 + $2 }') s (guest time)"
grep "^ankle-fw: \(frames\|error frames\|the driver\|cycle time\|wake\)" /tmp/sja.out | sed 's/^/VMTEST NOTE sja1000: /'
iproute2-ip -details -statistics link show can0 | sed 's/^/VMTEST NOTE can0: /'
echo "VMTEST PASS ankle-fw-sja1000 ($n commands, $strikes heel strikes, $walking walking cycles)"
