#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The SocketCAN backend on a real kernel CAN stack (vcan0 in a QEMU VM).
set -euo pipefail
cd "$(dirname "$0")/../.."
exec tools/vm/socketcan-vm.sh build/vm build/vm/bin/* -- \
    'vmtest selftest vcan0' \
    'vmtest exchange vcan0 5000'
