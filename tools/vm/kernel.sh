# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Sourced by the VM scripts: vm_kernel CACHE_DIR makes sure the Debian kernel
# package is downloaded (once) and unpacked in CACHE_DIR, and sets
#   vmlinuz  the kernel image
#   moddir   its modules (lib/modules/VERSION, uncompressed .ko files)
vm_kernel() {
    local cache=$1 pkg
    if ! ls "$cache"/kernel/boot/vmlinuz-* >/dev/null 2>&1; then
        pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
        if [ -z "$pkg" ] && [ "$(id -u)" -eq 0 ]; then
            apt-get update -qq >/dev/null
            pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
        fi
        [ -n "$pkg" ] || { echo "vm: cannot find the Debian kernel package (apt-get update?)" >&2; return 1; }
        echo "vm: downloading $pkg (once; cached in $cache)"
        (cd "$cache" && rm -f ./*.deb && apt-get download "$pkg" >/dev/null)
        rm -rf "$cache/kernel"
        dpkg -x "$cache"/*.deb "$cache/kernel"
    fi
    # shellcheck disable=SC2034 # for the caller
    vmlinuz=$(ls "$cache"/kernel/boot/vmlinuz-* | head -n 1)
    # shellcheck disable=SC2034 # for the caller
    moddir=$(ls -d "$cache"/kernel/lib/modules/* | head -n 1)
}
