#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The SocketCAN backend on a real kernel CAN stack (vcan0 in a QEMU VM).
set -euo pipefail
cd "$(dirname "$0")/../.."
# ankle-fw against the drive emulator process on vcan0: it must come up,
# reach ACTIVE, exchange frames and shut down with the drive's exit command.
# Exit status 0 means no fault; 3 means a fault was latched, which under
# software emulation can only be a late reply (stale_driver) or a late
# cycle (time) - the correct reaction, reported on the VMTEST line.
exec tools/vm/socketcan-vm.sh build/vm build/vm/bin/* profiles/pow.yaml -- \
    'vmtest selftest vcan0' \
    'vmtest exchange vcan0 5000' \
    'ankle-mitemu --can vcan0 --duration 6 & ankle-fw --can vcan0 --profile /data/pow.yaml --rate 500 --activate --duration 3 --log /tmp/fw.log 2>/tmp/fw.err; rc=$?; cat /tmp/fw.err; wait; n=$(grep -c " 001#" /tmp/fw.log); f=$(grep -o -- "-> FAULT.*" /tmp/fw.err); ok=1; grep -q "STANDBY -> ACTIVE" /tmp/fw.err || ok=0; tail -n 3 /tmp/fw.log | grep -q "001#FFFFFFFFFFFFFFFD" || ok=0; [ "$n" -gt 1000 ] || ok=0; [ $rc -eq 0 ] || { [ $rc -eq 3 ] && echo "$f" | grep -Eq "^-> FAULT( stale_driver| time)+$"; } || ok=0; if [ $ok -eq 1 ]; then echo "VMTEST PASS ankle-fw-on-vcan0 ($n commands, exit $rc ${f:-no fault})"; else echo "VMTEST FAIL ankle-fw-on-vcan0: exit $rc, $n commands, ${f:-no fault}"; exit 1; fi'
