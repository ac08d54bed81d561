#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Boot a Debian 12 VM whose PID 1 is systemd and run one test script in it,
# as root, from a service once the system is up; fail unless the script
# reports success. For what needs a real init: packages, units, journals.
#
# Usage: tools/vm/systemd-vm.sh OUT_DIR SCRIPT [FILE...]
#   SCRIPT  /bin/sh script; prints "VMTEST PASS name ..." / "VMTEST FAIL name: why"
#           lines, exits 0 only if everything passed
#   FILE    copied beside it into /root/vmtest/ (its working directory)
# The VM: the cached Debian kernel ($VM_CACHE, default OUT_DIR/cache, as
# tools/vm/socketcan-vm.sh), a root file system made once by debootstrap
# (minbase with systemd, udev, iproute2, kmod and the package's libraries;
# no network in the VM) packed into an ext4 image by mke2fs -d (no mount),
# cached in $SYSTEMD_VM_CACHE (default OUT_DIR/systemd-cache; rebuilt when the
# recipe or the kernel changes; the downloaded .debs are kept for that), and
# booted through a tiny busybox initramfs that loads the virtio and ext4
# modules and switch_roots into it. The image is opened with snapshot=on:
# a run never changes it. Guest time follows the instruction count (one vCPU,
# -icount, as socketcan-vm.sh): a loaded host makes the run slower, not late.
# The VM has one real CAN controller as well, can0: QEMU's Kvaser PCI card
# (SJA1000), alone on its bus (no other node acknowledges: bring-up and
# bit timing only; tools/vm/socketcan-vm.sh's vcan0 is for traffic).
# VM_TIMEOUT bounds the whole boot and run (default 300 s of wall time);
# VM_PREEMPT= (empty) boots the kernel's default preemption model.
set -euo pipefail
out=${1:?output dir}
script=${2:?test script}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out" "${VM_CACHE:-$out/cache}" "${SYSTEMD_VM_CACHE:-$out/systemd-cache}"
out=$(cd "$out" && pwd)
kcache=$(cd "${VM_CACHE:-$out/cache}" && pwd)
icache=$(cd "${SYSTEMD_VM_CACHE:-$out/systemd-cache}" && pwd)
say() { echo "systemd-vm: $*" >&2; }

# shellcheck source=tools/vm/kernel.sh # sets vmlinuz and moddir
. "$here/kernel.sh"
vm_kernel "$kcache"
kver=$(basename "$moddir")

# ---- the root image (cached) -----------------------------------------------------
suite=bookworm
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
packages=systemd,udev,iproute2,kmod,libyaml-0-2,libjansson4
# kernel modules: the CAN stack and vcan for the test, the SJA1000 driver of
# the VM's CAN card, virtio and ext4 for the initramfs
can_mods="can can-raw can-dev vcan sja1000 kvaser_pci"
boot_mods="virtio_pci virtio_blk ext4 crc32c_generic"
recipe="5 $suite $packages $kver $can_mods $boot_mods"
key=$(printf '%s' "$recipe" | sha256sum | cut -c1-12)
image=$icache/debian12-systemd-$key.ext4
bootmods=$icache/debian12-systemd-$key.mods

build_image() {
    local tmp=$icache/build.$$ root m
    rm -rf "$icache"/build.* # a failed build's (mounts never outlive it: below)
    mkdir -p "$tmp" "$icache/debs"
    root=$tmp/root
    say "building the Debian 12 root file system (once; cached in $icache)"
    # A private mount namespace: debootstrap's mounts of proc, sys and dev in
    # the new root end with it, even if it is killed, so nothing stays mounted
    # under build/ for a later rm -rf to walk into.
    if ! unshare --mount --propagation private debootstrap --variant=minbase \
        --include="$packages" --cache-dir="$icache/debs" "$suite" "$root" "$mirror" \
        >"$tmp/debootstrap.log" 2>&1; then
        tail -n 20 "$tmp/debootstrap.log" >&2
        say "debootstrap failed (log: $tmp/debootstrap.log)"
        return 1
    fi
    # the modules from the cached kernel, and their dependency lists
    mkdir -p "$root/lib/modules/$kver"
    cp "$moddir"/modules.builtin "$moddir"/modules.builtin.modinfo "$moddir"/modules.order \
        "$root/lib/modules/$kver/"
    local want
    for m in $can_mods $boot_mods virtio virtio_ring virtio_pci_legacy_dev \
        virtio_pci_modern_dev jbd2 mbcache crc16 libcrc32c; do
        want=$(cd "$moddir/kernel" && find . -name "$m.ko" -o -name "${m//-/_}.ko" | head -n 1)
        [ -n "$want" ] || { say "kernel module $m not in $moddir"; return 1; }
        mkdir -p "$root/lib/modules/$kver/kernel/$(dirname "$want")"
        cp "$moddir/kernel/$want" "$root/lib/modules/$kver/kernel/$want"
    done
    chroot "$root" depmod "$kver"
    mkdir -p "$tmp/mods"
    # shellcheck disable=SC2086 # a list of module names
    chroot "$root" modprobe -S "$kver" --show-depends -a $boot_mods | awk '$1 == "insmod" && !seen[$2]++ { print $2 }' |
        while read -r m; do cp "$root$m" "$tmp/mods/"; basename "$m" >>"$tmp/mods/order"; done
    # a quiet, quick system: no logins, a journal in memory, no timers' work
    for u in getty@tty1 serial-getty@ttyS0 getty-static e2scrub_reap apt-daily apt-daily-upgrade \
        apt-daily.timer apt-daily-upgrade.timer e2scrub_all.timer fstrim.timer dpkg-db-backup.timer; do
        case $u in *.*) ;; *) u=$u.service ;; esac
        ln -sf /dev/null "$root/etc/systemd/system/$u"
    done
    # dpkg without an fsync per file: the VM's disk is a throw-away snapshot
    echo force-unsafe-io >"$root/etc/dpkg/dpkg.cfg.d/vm-unsafe-io"
    mkdir -p "$root/etc/systemd/journald.conf.d"
    printf '[Journal]\nStorage=volatile\n' >"$root/etc/systemd/journald.conf.d/vm.conf"
    echo vm >"$root/etc/hostname"
    : >"$root/etc/fstab"
    rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
    mke2fs -q -t ext4 -L root -d "$root" "$tmp/image" 768M
    rm -f "$icache"/debian12-systemd-*.ext4
    rm -rf "$icache"/debian12-systemd-*.mods
    mv "$tmp/mods" "$bootmods"
    mv "$tmp/image" "$image"
    rm -rf "$tmp"
}
[ -f "$image" ] && [ -f "$bootmods/order" ] || build_image

# ---- the initramfs: modules, payload, init -----------------------------------------
ird=$out/initramfs
rm -rf "$ird"
mkdir -p "$ird"/{bin,dev,proc,sys,newroot,mods,payload}
cp /bin/busybox "$ird/bin/busybox"
for app in sh mount umount insmod switch_root mkdir cp cat ln sleep poweroff; do
    ln -s busybox "$ird/bin/$app"
done
cp "$bootmods"/* "$ird/mods/"
cp "$script" "$ird/payload/run.sh"
for f in "$@"; do cp "$f" "$ird/payload/"; done
cat >"$ird/payload/vmtest.service" <<'EOF'
[Unit]
Description=the test run of tools/vm/systemd-vm.sh
After=multi-user.target

[Service]
Type=oneshot
WorkingDirectory=/root/vmtest
StandardOutput=tty
StandardError=tty
TTYPath=/dev/ttyS0
# (the first echo ends the firmware's last console line: results start lines)
ExecStart=/bin/sh -c 'echo; sh ./run.sh || echo "VMTEST FAIL run.sh: exit $?"; echo "VMTEST DONE"; sync; systemctl poweroff --force --force'
EOF
cat >"$ird/init" <<'EOF'
#!/bin/sh
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
fatal() { echo "VMTEST FAIL initramfs: $*"; poweroff -f; }
while read -r m; do insmod "/mods/$m" || fatal "insmod $m"; done </mods/order
i=0
while [ ! -b /dev/vda ]; do i=$((i + 1)); [ $i -le 50 ] || fatal "no /dev/vda"; sleep 0.1; done
mount -t ext4 /dev/vda /newroot || fatal "cannot mount the root image"
mkdir -p /newroot/root/vmtest /newroot/etc/systemd/system/multi-user.target.wants
cp /payload/* /newroot/root/vmtest/
mv /newroot/root/vmtest/vmtest.service /newroot/etc/systemd/system/
ln -s /etc/systemd/system/vmtest.service /newroot/etc/systemd/system/multi-user.target.wants/
umount /proc /sys
mount --move /dev /newroot/dev
exec switch_root /newroot /lib/systemd/systemd
EOF
chmod +x "$ird/init"
(cd "$ird" && find . | cpio -o -H newc --quiet) >"$out/initramfs.cpio"

# ---- boot ----------------------------------------------------------------------------
# A fully preemptible kernel, as an ankle's board should run: with Debian's
# default (voluntary) the firmware's tick missed 1 or 2 deadlines in each run
# of tests/vm/test_package.sh (wake-ups up to 1.5 ms late), with it none.
preempt=${VM_PREEMPT-preempt=full}
log=$out/console.log
set +e
timeout "${VM_TIMEOUT:-300}" qemu-system-x86_64 -m 768 -smp 1 -icount shift=3,sleep=off \
    -nographic -no-reboot -nic none -object can-bus,id=cb0 -device kvaser_pci,canbus=cb0 \
    -kernel "$vmlinuz" -initrd "$out/initramfs.cpio" \
    -drive file="$image",format=raw,if=virtio,snapshot=on,cache=unsafe \
    -append "console=ttyS0 quiet loglevel=3 systemd.show_status=false panic=-1 oops=panic $preempt" \
    </dev/null >"$log" 2>&1
qrc=$?
set -e
lines=$(tr -d '\r' <"$log" | grep -aE '^VMTEST' || true)
[ -z "$lines" ] || printf '%s\n' "$lines"
pass=$(grep -c '^VMTEST PASS' <<<"$lines" || true)
fail=$(grep -c '^VMTEST FAIL' <<<"$lines" || true)
if [ $qrc -eq 124 ]; then
    say "the VM did not finish within ${VM_TIMEOUT:-300} s; console in $log"; exit 1
fi
if grep -aq 'Kernel panic' "$log"; then
    say "kernel panic; console in $log"; exit 1
fi
if ! grep -q '^VMTEST DONE$' <<<"$lines" || [ "$fail" -ne 0 ] || [ "$pass" -eq 0 ]; then
    say "$pass passed, $((fail > 0 ? fail : 1)) failed; console in $log"
    exit 1
fi
echo "systemd-vm: $pass passed, 0 failed"
