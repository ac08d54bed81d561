#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# The VM harness must fail when a test inside the VM fails (here: a test run
# against an interface that does not exist) and name the failure.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=$(VM_CACHE=build/vm/cache tools/vm/socketcan-vm.sh build/vm-harness build/vm/bin/* -- 'vmtest selftest vcan0' \
      'vmtest selftest vcan7' 2>&1)
rc=$?
echo "$out" | tail -n 4
[ $rc -ne 0 ] || { echo "the harness passed a failing run" >&2; exit 1; }
echo "$out" | grep -q 'VMTEST FAIL command-2' || { echo "failure not named" >&2; exit 1; }
echo "$out" | grep -q 'VMTEST PASS round-trips-10000' || { echo "first command did not run" >&2; exit 1; }
echo "test_vm_harness: ok (a failing in-VM test fails the run)"
