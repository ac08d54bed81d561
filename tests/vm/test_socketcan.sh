#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# The SocketCAN backend on a real kernel CAN stack (vcan0, and two emulated
# SJA1000 controllers can0 and can1 at 1 Mbit/s, in a QEMU VM whose clock
# follows its instruction count, so the verdicts do not depend on the
# host's load; see tools/vm/socketcan-vm.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p build/vm
python3 tests/firmware/linux/craft_profile.py escapes build/vm/crafted_escapes.yaml
python3 tests/firmware/linux/craft_profile.py truncated profiles/pass.yaml build/vm/truncated_pass.yaml
python3 tests/firmware/linux/craft_profile.py invalid build/vm/invalid.yaml
VM_KVASER=1 exec tools/vm/socketcan-vm.sh build/vm build/vm/bin/* profiles/pow.yaml profiles/pass.yaml \
    build/vm/crafted_escapes.yaml build/vm/truncated_pass.yaml build/vm/invalid.yaml tests/vm/fw_on_vcan.sh tests/vm/fw_unix.sh \
    tests/vm/fw_selfcheck.sh tests/vm/fw_cia402.sh firmware/linux/device-epos4.yaml \
    tests/vm/fw_sja1000.sh -- \
    'vmtest selftest vcan0' \
    'vmtest exchange vcan0 5000' \
    'iproute2-ip link set can0 txqueuelen 10; vmtest controller can0 can1; rc=$?; iproute2-ip link set can0 txqueuelen 1000; exit $rc' \
    'fw_sja1000.sh' \
    'fw_on_vcan.sh' \
    'fw_selfcheck.sh' \
    'fw_cia402.sh' \
    'fw_unix.sh'
