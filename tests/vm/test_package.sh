#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# The Debian package (make deb) installed, started, stopped and purged on a
# Debian 12 VM that boots systemd (tools/vm/systemd-vm.sh; the checks are
# tests/vm/pkg_in_vm.sh), and then the same from `make install`. The first run builds the VM's root image (a few
# minutes, downloads); later runs reuse it from build/vm-pkg/systemd-cache.
set -euo pipefail
cd "$(dirname "$0")/../.."
export VM_CACHE=${VM_CACHE:-build/vm/cache} # the kernel, shared with test_socketcan.sh
export VM_TIMEOUT=${VM_TIMEOUT:-600}        # wall time: only a hang ends the run
out=$(make -s --no-print-directory deb)
deb=$(sed -n 's/^deb: \([^ ]*\.deb\) .*/\1/p' <<<"$out")
[ -f "$deb" ] || { echo "make deb gave no package: $out" >&2; exit 1; }
# the other way in: make install with the default PREFIX, staged here, unpacked in the VM
stage=build/vm-pkg/make-install
rm -rf "$stage"
make -s --no-print-directory install DESTDIR="$PWD/$stage" >/dev/null
tar -czf build/vm-pkg/make-install.tar.gz --owner=0 --group=0 -C "$stage" .
exec tools/vm/systemd-vm.sh build/vm-pkg tests/vm/pkg_in_vm.sh "$deb" \
    build/vm-pkg/make-install.tar.gz
