#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The SocketCAN backend on a real kernel CAN stack (vcan0 in a QEMU VM).
set -euo pipefail
cd "$(dirname "$0")/../.."
# ankle-fw against the drive emulator process on vcan0: it must come up,
# reach ACTIVE, exchange frames and shut down cleanly (exit status 0 means
# no fault at all; under software emulation a late reply can latch
# stale_driver, exit status 3, which is reported and counted as a failure).
exec tools/vm/socketcan-vm.sh build/vm build/vm/bin/* profiles/pow.yaml -- \
    'vmtest selftest vcan0' \
    'vmtest exchange vcan0 5000' \
    'ankle-mitemu --can vcan0 --duration 6 & ankle-fw --can vcan0 --profile /data/pow.yaml --rate 500 --activate --duration 3 --log /tmp/fw.log 2>/tmp/fw.err; rc=$?; cat /tmp/fw.err; wait; grep -c "001#" /tmp/fw.log; grep -q "STANDBY -> ACTIVE" /tmp/fw.err && grep -q "001#FFFFFFFFFFFFFFFD" /tmp/fw.log && [ $rc -eq 0 ] && echo "VMTEST PASS ankle-fw-on-vcan0" || { echo "VMTEST FAIL ankle-fw-on-vcan0: rc $rc"; exit 1; }'
