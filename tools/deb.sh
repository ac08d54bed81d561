#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Build the Debian package from a staged `make install` (PREFIX=/usr) with
# dpkg-deb: no debhelper. Strips the programs, adds the Debian copyright and
# changelog, every file under /etc as a conffile, the maintainer scripts of
# firmware/linux/deb/, md5sums, manual pages from each program's --help,
# and Depends from dpkg-shlibdeps (plus iproute2 for ankle-can@.service).
# Usage: tools/deb.sh ROOT DEB_ARCH OUT_DIR HELP_DIR
#   ROOT      the staged tree (emptied of DEBIAN/ and rebuilt in place)
#   DEB_ARCH  amd64, arm64 or armhf; OUT_DIR gets ankle-ctl_VERSION_ARCH.deb
#   HELP_DIR  the same programs built for this machine (their --help makes
#             the manual pages; for DEB_ARCH of this machine, the same build)
# Environment: DEB_VERSION (default tools/deb-version.sh), DEB_MAINTAINER.
set -euo pipefail
root=$(cd "${1:?staged root}" && pwd)
arch=${2:?Debian architecture}
out=${3:?output folder}
help_dir=${4:?folder of programs that run here}
src=$(cd "$(dirname "$0")/.." && pwd)
deb=$src/firmware/linux/deb
version=${DEB_VERSION:-$(cd "$src" && tools/deb-version.sh)}
maintainer=${DEB_MAINTAINER:-ankle-ctl maintainers <maintainers@users.noreply.anklectl.example>}
git=$(cd "$src" && git describe --always --dirty 2>/dev/null || echo unknown)
case "$arch" in
amd64) triplet=x86_64-linux-gnu ;;
arm64) triplet=aarch64-linux-gnu ;;
armhf) triplet=arm-linux-gnueabihf ;;
*) echo "deb: unknown architecture $arch" >&2; exit 2 ;;
esac
fail() { echo "deb: $*" >&2; exit 1; }
[ -x "$root/usr/bin/ankle-fw" ] || fail "$root is not a staged install (no usr/bin/ankle-fw)"

# Programs: stripped with the architecture's binutils, checked to be that architecture.
strip=$triplet-strip
command -v "$strip" >/dev/null || strip="strip"
want=$(case $arch in amd64) echo x86-64 ;; arm64) echo aarch64 ;; armhf) echo ARM, ;; esac)
for f in "$root"/usr/bin/*; do
    file -b "$f" | grep -q "$want" || fail "$f is not a $arch program: $(file -b "$f")"
    "$strip" --strip-unneeded --remove-section=.comment --remove-section=.note "$f"
done

# Manual pages.
declare -A summary=(
    [ankle-fw]="the ankle-ctl firmware on embedded Linux"
    [ankle-profile]="check, show, plot and sign ankle-ctl torque profiles"
    [ankle-candecode]="decode a candump log of the ankle's CAN bus to JSON Lines"
    [ankle-mitemu]="emulate the ankle's MIT drive on a CAN interface (bench tests)"
    [ankle-report]="draw ankle-ctl telemetry logs and SIL runs side by side (SVG, HTML)"
)
man=$root/usr/share/man/man1
install -d "$man"
for f in "$root"/usr/bin/*; do
    p=$(basename "$f")
    [ -n "${summary[$p]:-}" ] || fail "no manual page summary for $p (tools/deb.sh)"
    "$src/tools/help2man.sh" "$help_dir/$p" "${summary[$p]}" "$version" | gzip -9n >"$man/$p.1.gz"
done

# Debian's documentation files: the copyright file stands for LICENSE.
doc=$root/usr/share/doc/ankle-ctl
install -d "$doc"
install -m 0644 "$deb/copyright" "$doc/copyright"
rm -f "$doc/LICENSE"
date=$(cd "$src" && git log -1 --format=%aD 2>/dev/null || date -R)
printf 'ankle-ctl (%s) unstable; urgency=medium\n\n  * Built from git %s.\n\n -- %s  %s\n' \
    "$version" "$git" "$maintainer" "$date" | gzip -9n >"$doc/changelog.gz"
find "$root" -type d -exec chmod 0755 {} +
chmod 0750 "$root/var/log/ankle-ctl" 2>/dev/null || true

# Control files.
rm -rf "$root/DEBIAN"
install -d "$root/DEBIAN"
for s in postinst prerm postrm; do install -m 0755 "$deb/$s" "$root/DEBIAN/$s"; done
(cd "$root" && find etc -type f | sort | sed 's|^|/|') >"$root/DEBIAN/conffiles"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/debian"
printf 'Source: ankle-ctl\n\nPackage: ankle-ctl\nArchitecture: any\n' >"$work/debian/control"
progs=()
for f in "$root"/usr/bin/*; do progs+=("-e$f"); done
shlibs=$(cd "$work" && DEB_HOST_ARCH=$arch DEB_HOST_MULTIARCH=$triplet \
    dpkg-shlibdeps -O "${progs[@]}" 2>"$work/shlibdeps.err") ||
    fail "dpkg-shlibdeps: $(cat "$work/shlibdeps.err")"
depends=${shlibs#shlibs:Depends=}
[ -n "$depends" ] && [ "$depends" != "$shlibs" ] || fail "dpkg-shlibdeps gave '$shlibs'"
depends="$depends, iproute2"
size=$(du -sk --exclude=DEBIAN "$root" | cut -f1)
sed -e "s|@VERSION@|$version|" -e "s|@ARCH@|$arch|" -e "s|@MAINTAINER@|$maintainer|" \
    -e "s|@SIZE@|$size|" -e "s|@DEPENDS@|$depends|" -e "s|@GIT@|$git|" \
    "$deb/control.in" >"$root/DEBIAN/control"
(cd "$root" && find . -path ./DEBIAN -prune -o -type f -print | sed 's|^\./||' | sort |
    xargs md5sum) >"$root/DEBIAN/md5sums"

mkdir -p "$out"
rm -f "$out"/ankle-ctl_*_"$arch".deb # one package in the folder: the one to copy to a board
pkg=$out/ankle-ctl_${version}_$arch.deb
dpkg-deb --root-owner-group -Zxz --build "$root" "$pkg" >/dev/null
echo "deb: $pkg ($depends)"
