#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Run commands inside a small QEMU VM with a Debian kernel and vcan0, and fail
# unless every one of them reports success. This machine's kernel has no CAN.
#
# Usage: tools/vm/socketcan-vm.sh OUT_DIR FILE... -- 'CMD' ['CMD'...]
#   FILE  static binaries and *.sh scripts, copied to /bin in the VM (*.yaml
#         files go to /data)
#   CMD   shell commands run in order inside the VM; each must exit 0
# The kernel package and the unpacked kernel are cached in $VM_CACHE
# (default OUT_DIR/cache).
#
# Time in the VM: one vCPU with -icount shift=3,sleep=off. Guest time then
# advances with the instructions it executes (8 ns each, a 125 MIPS machine)
# and jumps over idle periods, so a test's timing inside the VM is the same
# on an idle and on a loaded host; the host's load only changes how long the
# run takes in wall time. Without it, a 1 kHz loop under TCG misses
# deadlines whenever the host is busy (VM_QEMU_TIME overrides it).
#
# Real CAN controllers: VM_KVASER=1 adds two emulated Kvaser PCI cards
# (SJA1000) on one QEMU CAN bus, loads sja1000 and kvaser_pci, and brings
# them up as can0 and can1 at 1 Mbit/s (restart-ms 100, txqueuelen 1000) with
# iproute2's own ip (busybox's cannot set a bitrate), copied in with its
# libraries as /bin/iproute2-ip.
set -euo pipefail
out=${1:?output dir}; shift
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[ $# -gt 0 ] || { echo "socketcan-vm: no commands" >&2; exit 2; }

mkdir -p "$out" "${VM_CACHE:-$out/cache}"
cache=$(cd "${VM_CACHE:-$out/cache}" && pwd)

# ---- kernel (cached) ---------------------------------------------------------
# shellcheck source=tools/vm/kernel.sh # sets vmlinuz and moddir
. "$(dirname "$0")/kernel.sh"
vm_kernel "$cache"

# ---- initramfs ---------------------------------------------------------------
root="$out/initramfs"
rm -rf "$root"
mkdir -p "$root"/{bin,proc,sys,dev,tmp,mods,cmds}
cp /bin/busybox "$root/bin/busybox"
for app in $(busybox --list); do [ "$app" = busybox ] || ln -sf busybox "$root/bin/$app"; done
mkdir -p "$root/etc"
printf 'root:x:0:0::/:/bin/sh\nnobody:x:65534:65534::/tmp:/bin/sh\n' >"$root/etc/passwd"
printf 'root:x:0:\nnobody:x:65534:\n' >"$root/etc/group"
mods="net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko"
[ "${VM_KVASER:-0}" = 1 ] && mods="$mods drivers/net/can/sja1000/sja1000.ko drivers/net/can/sja1000/kvaser_pci.ko"
for m in $mods; do
    src="$moddir/kernel/$m"
    if [ -f "$src" ]; then cp "$src" "$root/mods/"
    elif [ -f "$src.xz" ]; then xz -dc "$src.xz" >"$root/mods/$(basename "$m")"
    else echo "socketcan-vm: kernel module $m not found" >&2; exit 1; fi
done
if [ "${VM_KVASER:-0}" = 1 ]; then
    ipbin=$(command -v ip)
    cp "$ipbin" "$root/bin/iproute2-ip"
    for lib in $(ldd "$ipbin" | awk '/=> \//{print $3} /^\t\/lib/{print $1}'); do
        mkdir -p "$root$(dirname "$lib")"
        cp -L "$lib" "$root$lib"
    done
fi
mkdir -p "$root/data"
for b in "${bins[@]}"; do
    case "$b" in
    *.yaml) cp "$b" "$root/data/" ;;
    *.sh) cp "$b" "$root/bin/" && chmod +x "$root/bin/$(basename "$b")" ;;
    *) cp "$b" "$root/bin/" ;;
    esac
done
{
    echo '#!/bin/sh'
    echo 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev'
    echo 'for m in can can-raw can-dev vcan; do insmod /mods/$m.ko || echo "VMTEST FAIL insmod-$m: insmod failed"; done'
    echo 'ip link add dev vcan0 type vcan && ip link set vcan0 up || echo "VMTEST FAIL vcan0: could not create"'
    if [ "${VM_KVASER:-0}" = 1 ]; then
        echo 'for m in sja1000 kvaser_pci; do insmod /mods/$m.ko || echo "VMTEST FAIL insmod-$m: insmod failed"; done'
        echo 'for i in can0 can1; do'
        echo '    iproute2-ip link set $i type can bitrate 1000000 restart-ms 100 &&'
        echo '        iproute2-ip link set $i txqueuelen 1000 up || echo "VMTEST FAIL $i: could not bring it up"'
        echo 'done'
    fi
    echo 'fails=0'
    i=0
    for c in "$@"; do
        i=$((i + 1))
        printf '%s\n' "$c" >"$root/cmds/$i.sh"
        printf 'echo "VMTEST RUN %d: $(cat /cmds/%d.sh)"\n' "$i" "$i"
        printf 'sh /cmds/%d.sh || { echo "VMTEST FAIL command-%d: exit $?"; fails=$((fails + 1)); }\n' "$i" "$i"
    done
    echo 'echo "VMTEST DONE failures=$fails"'
    echo 'poweroff -f'
} >"$root/init"
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$out/initramfs.gz"

# ---- boot --------------------------------------------------------------------
log="$out/console.log"
set +e
cards=()
[ "${VM_KVASER:-0}" = 1 ] &&
    cards=(-object can-bus,id=cb0 -device kvaser_pci,canbus=cb0 -device kvaser_pci,canbus=cb0)
timeout "${VM_TIMEOUT:-240}" qemu-system-x86_64 -m 512 ${VM_QEMU_TIME:--smp 1 -icount shift=3,sleep=off} -nographic -no-reboot \
    "${cards[@]}" \
    -kernel "$vmlinuz" -initrd "$out/initramfs.gz" \
    -append "console=ttyS0 quiet panic=-1 oops=panic" </dev/null >"$log" 2>&1
qrc=$?
set -e
tr -d '\r' <"$log" | grep -E '^VMTEST' || true
pass=$(tr -d '\r' <"$log" | grep -c '^VMTEST PASS' || true)
fail=$(tr -d '\r' <"$log" | grep -c '^VMTEST FAIL' || true)
if [ $qrc -eq 124 ]; then
    echo "socketcan-vm: the VM hung (timeout); console in $log" >&2; exit 1
fi
if grep -q 'Kernel panic' "$log"; then
    echo "socketcan-vm: kernel panic; console in $log" >&2; exit 1
fi
if ! tr -d '\r' <"$log" | grep -q '^VMTEST DONE failures=0$'; then
    echo "socketcan-vm: a command failed or the run did not finish; console in $log" >&2
    echo "socketcan-vm: $pass passed, $((fail > 0 ? fail : 1)) failed"
    exit 1
fi
[ "$fail" -eq 0 ] || { echo "socketcan-vm: $pass passed, $fail failed"; exit 1; }
echo "socketcan-vm: $pass passed, 0 failed"
