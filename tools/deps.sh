#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Check (and, as root with apt-get, install) the Debian packages a make goal needs.
# Usage: tools/deps.sh run|test|bench|cross|deb|mcu
# A package named NAME:ARCH comes from Debian's multiarch archive; the
# architecture is added to dpkg first (root only).
set -euo pipefail

run_pkgs=(gcc make libc6-dev libyaml-dev libjansson-dev
          libopenmpi-dev openmpi-bin) # ankle-tune across machines (mpirun)
test_pkgs=("${run_pkgs[@]}" libcmocka-dev gcc-arm-none-eabi libnewlib-arm-none-eabi
           clang libclang-rt-14-dev clang-format cppcheck
           qemu-system-x86 busybox-static cpio gzip
           iproute2 # its own ip, copied into the VM: busybox's cannot set a CAN bitrate
           qemu-system-arm # the STM32F405 images in QEMU's netduinoplus2 (tests/firmware/stm32f4/)
           python3-can # the candump log against python-can (tests/hal/test_candump_python_can.sh)
           python3-cffi python3-pytest # the Python module over libankle and its tests (tests/sim_plant/api/)
           gcc-aarch64-linux-gnu qemu-user libc6-dev:arm64 libyaml-dev:arm64 libjansson-dev:arm64
           # the package test (tests/vm/test_package.sh): make deb for both architectures,
           # systemd-analyze verify, lintian; the Debian 12 VM that boots systemd:
           # debootstrap (its root file system), e2fsprogs (mke2fs -d: an image
           # without mounting)
           dpkg-dev file systemd lintian debootstrap e2fsprogs
           # ankle-report's HTML page opened and screenshot in a browser, its pixels
           # counted (tests/tools/test_ankle_report.sh)
           chromium python3-pil)
cross_pkgs=("${run_pkgs[@]}" gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf qemu-user
            libc6-dev:arm64 libyaml-dev:arm64 libjansson-dev:arm64 libc6-dev:armhf libyaml-dev:armhf
            libjansson-dev:armhf)

bench_pkgs=("${run_pkgs[@]}" gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-user
            qemu-system-arm # the whole tick on the emulated STM32F405 (tests/bench/bench_m4_tick.sh)
            rt-tests) # cyclictest: the latency reference of tests/bench/bench_latency.sh
# make stm32f4: the bare-metal images (newlib-nano is in libnewlib-arm-none-eabi)
mcu_pkgs=(gcc-arm-none-eabi libnewlib-arm-none-eabi)
# make deb: dpkg-shlibdeps (dpkg-dev) for Depends, file to check each program's architecture
deb_pkgs=(dpkg-dev file binutils)

case "${1:-}" in
run) pkgs=("${run_pkgs[@]}") ;;
test) pkgs=("${test_pkgs[@]}") ;;
bench) pkgs=("${bench_pkgs[@]}") ;;
mcu) pkgs=("${mcu_pkgs[@]}") ;;
cross) pkgs=("${cross_pkgs[@]}") ;;
deb) pkgs=("${deb_pkgs[@]}") ;;
*) echo "usage: $0 run|test|bench|cross|deb|mcu" >&2; exit 2 ;;
esac

missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "deps: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    for p in "${missing[@]}"; do
        arch=${p#*:}
        if [ "$arch" != "$p" ] && ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
            dpkg --add-architecture "$arch"
        fi
    done
    apt-get update -qq >/dev/null
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    exit 0
fi
echo "deps: missing Debian packages: ${missing[*]}" >&2
echo "deps: install them with: sudo apt-get install ${missing[*]}" >&2
exit 1
