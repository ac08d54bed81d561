#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# make install and make deb on this machine (the package on a system that
# boots systemd: tests/vm/test_package.sh):
#   1. tools/deb-version.sh: releases, commits after one, no tag, dirty trees;
#   2. the unit helpers against fakes: ankle-fw-start's arguments, dated names
#      that never overwrite, yes/no only, reload and reset signals ignored
#      until ankle-fw has its handlers; ankle-can-up's ip calls for a real
#      controller, a vcan, a non-CAN link and a bad value;
#   3. make install (default PREFIX, PREFIX=/usr, ARCH=arm64, PYTHON_API=no):
#      paths, no placeholder left, a second install keeps an edited /etc
#      file, libankle and the Python module ankle_ctl where Debian's python3
#      finds it, the installed module loading an installed profile;
#   4. make deb and make deb ARCH=arm64: name, control fields, conffiles,
#      maintainer scripts, stripped programs of the architecture, manual
#      pages, no Python API, and lintian (when installed) without an error or a warning.
set -uo pipefail
cd "$(dirname "$0")/../../.." || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sysd=firmware/linux/systemd

# ---- 1. the version ------------------------------------------------------------------
while read -r desc count want; do
    got=$(tools/deb-version.sh "$desc" "$count") || fail "deb-version.sh $desc $count failed"
    [ "$got" = "$want" ] || fail "deb-version.sh $desc $count: '$got', expected '$want'"
done <<'EOF'
v1.2.0-0-gabc1234 7 1.2.0
v1.2.0-5-gabc1234 12 1.2.0+git5.gabc1234
v1.2.0-5-gabc1234-dirty 12 1.2.0+git5.gabc1234.dirty
v1.2.0-0-gabc1234-dirty 7 1.2.0+dirty
v1.3-rc1-0-gabc1234 7 1.3~rc1
abc1234 103 0~git103.gabc1234
abc1234-dirty 103 0~git103.gabc1234.dirty
EOF
for bad in "v1:2-0-gabc 1" "release 1" "abc1234 x"; do
    # shellcheck disable=SC2086 # two words
    tools/deb-version.sh $bad >/dev/null 2>&1 && fail "deb-version.sh accepted '$bad'"
done
dpkg --compare-versions 0~git103.gabc1234 lt 0.1 && dpkg --compare-versions 1.3~rc1 lt 1.3 &&
    dpkg --compare-versions 1.2.0 lt 1.2.0+git5.gabc1234 || fail "version order"
here=$(tools/deb-version.sh) || fail "no version for this tree"
echo "version: ok (this tree: $here)"

# ---- 2a. ankle-fw-start against a fake ankle-fw -------------------------------------------
mkdir -p "$tmp/bin" "$tmp/logs"
cat >"$tmp/bin/ankle-fw" <<'EOF'
#!/bin/sh
echo "$*" >"$FAKE_OUT"
grep '^SigIgn:' /proc/$$/status >>"$FAKE_OUT"
EOF
chmod +x "$tmp/bin/ankle-fw"
sed -e "s|@BINDIR@|$tmp/bin|g" -e "s|@SYSCONFDIR@|/etc|g" $sysd/ankle-fw-start.in >"$tmp/fw-start"
start() { # ENV... : runs the helper for can0, the fake's arguments in $tmp/args
    rm -f "$tmp/args"
    env -i PATH=/usr/bin:/bin LOGS_DIRECTORY="$tmp/logs" FAKE_OUT="$tmp/args" "$@" \
        sh "$tmp/fw-start" can0 >"$tmp/start.out" 2>&1
}
start || fail "ankle-fw-start: $(cat "$tmp/start.out")"
args=$(head -n 1 "$tmp/args")
[[ "$args" =~ ^run\ --config\ /etc/ankle-ctl/device.yaml\ --profile\ /etc/ankle-ctl/profile.yaml\ --can\ can0\ --telemetry\ $tmp/logs/telemetry-can0-([0-9]{8}T[0-9]{6}Z).csv\ --log\ $tmp/logs/frames-can0-([0-9]{8}T[0-9]{6}Z).log$ ]] ||
    fail "ankle-fw-start ran: $args"
# SIGHUP (bit 1) and SIGUSR1 (bit 10) ignored when ankle-fw starts
ign=$((0x$(sed -n 's/^SigIgn:[[:space:]]*//p' "$tmp/args")))
[ $((ign & 0x1)) -ne 0 ] && [ $((ign & 0x200)) -ne 0 ] || fail "SIGHUP/SIGUSR1 not ignored: $(tail -n 1 "$tmp/args")"
start ANKLE_FW_ACTIVATE=yes ANKLE_FW_TELEMETRY=no ANKLE_FW_FRAME_LOG=no || fail "ankle-fw-start: $(cat "$tmp/start.out")"
[ "$(head -n 1 "$tmp/args")" = "run --config /etc/ankle-ctl/device.yaml --profile /etc/ankle-ctl/profile.yaml --can can0 --activate" ] ||
    fail "ACTIVATE=yes, no logs: $(head -n 1 "$tmp/args")"
for v in Yes 1 true " yes"; do
    start ANKLE_FW_ACTIVATE="$v"
    rc=$?
    [ $rc -eq 2 ] && [ ! -e "$tmp/args" ] || fail "ANKLE_FW_ACTIVATE='$v': exit $rc, ran: $(cat "$tmp/args" 2>/dev/null)"
    grep -q "ANKLE_FW_ACTIVATE must be yes or no, got '$v'" "$tmp/start.out" || fail "no reason: $(cat "$tmp/start.out")"
done
# a name that exists is never reused (a clock that repeats itself)
now=$(date -u +%s)
for d in -1 0 1 2; do
    s=$(date -u -d "@$((now + d))" +%Y%m%dT%H%M%SZ)
    : >"$tmp/logs/telemetry-can0-$s.csv"
    : >"$tmp/logs/frames-can0-$s.log"
done
start || fail "ankle-fw-start: $(cat "$tmp/start.out")"
grep -Eq -- "--telemetry $tmp/logs/telemetry-can0-[0-9T]{15}Z-1\.csv --log $tmp/logs/frames-can0-[0-9T]{15}Z-1\.log$" "$tmp/args" ||
    fail "an existing log name was reused: $(head -n 1 "$tmp/args")"
echo "ankle-fw-start: ok"

# ---- 2b. ankle-can-up against a fake ip ---------------------------------------------------
cat >"$tmp/bin/ip" <<'EOF'
#!/bin/sh
echo "ip $*" >>"$FAKE_OUT"
case "$*" in
"-details -json link show dev "*)
    case $FAKE_KIND in
    none) exit 1 ;;
    ether) echo '[{"ifname":"eth0","link_type":"ether"}]' ;;
    *) echo "[{\"ifname\":\"x\",\"link_type\":\"can\",\"linkinfo\":{\"info_kind\":\"$FAKE_KIND\"}}]" ;;
    esac ;;
"-details link show dev "*) printf '    can state ERROR-ACTIVE restart-ms 100\n\t  bitrate 1000000 sample-point 0.750\n' ;;
esac
EOF
chmod +x "$tmp/bin/ip"
canup() { # KIND ENV... : ip calls in $tmp/ip
    local kind=$1
    shift
    rm -f "$tmp/ip"
    env -i PATH="$tmp/bin:/usr/bin:/bin" FAKE_OUT="$tmp/ip" FAKE_KIND="$kind" "$@" \
        sh $sysd/ankle-can-up.in can0 >"$tmp/can.out" 2>&1
}
sets() { grep -vs -- '-details' "$tmp/ip" | tr '\n' ';'; }
canup can || fail "ankle-can-up (can): $(cat "$tmp/can.out")"
[ "$(sets)" = "ip link set dev can0 down;ip link set dev can0 type can bitrate 1000000 restart-ms 100;ip link set dev can0 txqueuelen 1000;ip link set dev can0 up;" ] ||
    fail "ankle-can-up (can), defaults: $(sets)"
canup can CAN_BITRATE=500000 CAN_RESTART_MS=0 CAN_TXQUEUELEN=200 "CAN_OPTIONS=sample-point 0.875" ||
    fail "ankle-can-up (can): $(cat "$tmp/can.out")"
[ "$(sets)" = "ip link set dev can0 down;ip link set dev can0 type can bitrate 500000 restart-ms 0 sample-point 0.875;ip link set dev can0 txqueuelen 200;ip link set dev can0 up;" ] ||
    fail "ankle-can-up (can), can.env values: $(sets)"
canup vcan || fail "ankle-can-up (vcan): $(cat "$tmp/can.out")"
[ "$(sets)" = "ip link set dev can0 down;ip link set dev can0 txqueuelen 1000;ip link set dev can0 up;" ] ||
    fail "ankle-can-up (vcan): $(sets)"
grep -q "without bit timing" "$tmp/can.out" || fail "ankle-can-up (vcan): no note"
# shellcheck disable=SC2089,SC2090 # quotes only in the messages, after the colon
for c in "ether:not a CAN interface" "none:no interface can0" "can CAN_BITRATE=1M:CAN_BITRATE must be a whole number, got '1M'" \
    "can CAN_TXQUEUELEN=10x:CAN_TXQUEUELEN must be a whole number, got '10x'"; do
    # shellcheck disable=SC2086 # KIND and ENV
    canup ${c%%:*} && fail "ankle-can-up accepted ${c%%:*}"
    grep -q "${c#*:}" "$tmp/can.out" || fail "ankle-can-up ${c%%:*}: $(cat "$tmp/can.out")"
    [ -z "$(sets)" ] || fail "ankle-can-up ${c%%:*} changed the link: $(sets)"
done
env -i PATH="$tmp/bin:/usr/bin:/bin" FAKE_OUT="$tmp/ip2" sh $sysd/ankle-can-up.in --down can0 &&
    [ "$(cat "$tmp/ip2")" = "ip link set dev can0 down" ] || fail "ankle-can-up --down: $(cat "$tmp/ip2")"
echo "ankle-can-up: ok"

# ---- 3. make install -------------------------------------------------------------------------
inst() { # DIR ARGS...
    local d=$1
    shift
    make -s --no-print-directory install DESTDIR="$d" "$@" >"$tmp/install.out" 2>&1 ||
        fail "make install $*: $(tail -n 20 "$tmp/install.out")"
}
d=$tmp/local
inst "$d"
for f in bin/ankle-fw bin/ankle-profile bin/ankle-candecode bin/ankle-mitemu bin/ankle-report \
    libexec/ankle-ctl/ankle-fw-start libexec/ankle-ctl/ankle-can-up; do
    [ -x "$d/usr/local/$f" ] || fail "make install: no /usr/local/$f"
done
for f in lib/systemd/system/ankle-fw@.service lib/systemd/system/ankle-can@.service \
    share/ankle-ctl/profiles/pow.yaml share/ankle-ctl/defaults/device.yaml share/doc/ankle-ctl/README.md; do
    [ -f "$d/usr/local/$f" ] || fail "make install: no /usr/local/$f"
done
[ "$(ls "$d/usr/local/share/ankle-ctl/profiles" | wc -l)" -eq "$(ls profiles/*.yaml | wc -l)" ] || fail "not every profile"
cmp -s "$d/etc/ankle-ctl/device.yaml" firmware/linux/device.yaml || fail "/etc/ankle-ctl/device.yaml"
cmp -s "$d/etc/ankle-ctl/profile.yaml" profiles/pow.yaml || fail "/etc/ankle-ctl/profile.yaml"
grep -rl '@[A-Z]*DIR@' "$d" && fail "a placeholder left in the installed files"
grep -q '^ExecStartPre=/usr/local/bin/ankle-fw selfcheck --config /etc/ankle-ctl/device.yaml --can %i$' \
    "$d/usr/local/lib/systemd/system/ankle-fw@.service" || fail "ExecStartPre: $(grep ExecStartPre "$d/usr/local/lib/systemd/system/ankle-fw@.service")"
file "$d/usr/local/bin/ankle-fw" | grep -q x86-64 || fail "not this machine's ankle-fw"
# the C API and the Python module: the library where ankle_ctl says it is,
# and the installed module over the installed library loads an installed profile
py=$(/usr/bin/python3 -c 'import sys; print("python%d.%d" % sys.version_info[:2])')
pydir=$d/usr/local/lib/$py/dist-packages
for f in lib/libankle.so.1 include/ankle_api.h lib/$py/dist-packages/ankle_ctl/__init__.py \
    share/doc/ankle-ctl/examples/osl_loop.py; do
    [ -f "$d/usr/local/$f" ] || fail "make install: no /usr/local/$f"
done
[ "$(readlink "$d/usr/local/lib/libankle.so")" = libankle.so.1 ] || fail "libankle.so is not a link to libankle.so.1"
objdump -p "$d/usr/local/lib/libankle.so.1" | grep -q 'SONAME *libankle\.so\.1$' || fail "libankle.so.1: no SONAME"
grep -qx 'LIBRARY = "/usr/local/lib/libankle.so.1"' "$pydir/ankle_ctl/_library.py" ||
    fail "ankle_ctl/_library.py: $(cat "$pydir/ankle_ctl/_library.py")"
(cd "$tmp" && env -i PATH=/usr/bin:/bin PYTHONPATH="$pydir" PYTHONDONTWRITEBYTECODE=1 \
    ANKLE_CTL_LIBRARY="$d/usr/local/lib/libankle.so.1" /usr/bin/python3 -c '
import sys, ankle_ctl
assert ankle_ctl.__file__.startswith(sys.argv[1]), ankle_ctl.__file__
assert ankle_ctl.api_version() == ankle_ctl.API_VERSION
p = ankle_ctl.Profile(sys.argv[2])
out = ankle_ctl.Controller(p, 1000).step(0.0, 0.0, 0.0, 0.0)
assert p.name == "POW" and out.state == "damping", (p.name, out)
' "$pydir" "$d/usr/local/share/ankle-ctl/profiles/pow.yaml") >"$tmp/py.out" 2>&1 ||
    fail "the installed ankle_ctl: $(cat "$tmp/py.out")"
echo "# edited" >>"$d/etc/ankle-ctl/device.yaml"
cp "$d/etc/ankle-ctl/device.yaml" "$tmp/edited"
inst "$d"
cmp -s "$d/etc/ankle-ctl/device.yaml" "$tmp/edited" || fail "a second make install replaced an edited device.yaml"
grep -q "kept $d/etc/ankle-ctl/device.yaml" "$tmp/install.out" || fail "no note on the kept file: $(cat "$tmp/install.out")"
inst "$tmp/usr" PREFIX=/usr
[ -x "$tmp/usr/usr/bin/ankle-fw" ] && [ -f "$tmp/usr/usr/lib/systemd/system/ankle-fw@.service" ] ||
    fail "make install PREFIX=/usr"
grep -q '^ExecStart=/usr/libexec/ankle-ctl/ankle-fw-start %i$' "$tmp/usr/usr/lib/systemd/system/ankle-fw@.service" ||
    fail "PREFIX=/usr: $(grep ^ExecStart= "$tmp/usr/usr/lib/systemd/system/ankle-fw@.service")"
grep -qx 'LIBRARY = "/usr/lib/libankle.so.1"' "$tmp/usr/usr/lib/python3/dist-packages/ankle_ctl/_library.py" ||
    fail "PREFIX=/usr: ankle_ctl not in /usr/lib/python3/dist-packages, or not told /usr/lib/libankle.so.1"
inst "$tmp/nopy" PYTHON_API=no
[ ! -e "$tmp/nopy/usr/local/lib/libankle.so.1" ] && [ -z "$(find "$tmp/nopy" -name 'ankle_ctl' -o -name 'ankle_api.h')" ] ||
    fail "PYTHON_API=no installed the Python API"
inst "$tmp/arm64" ARCH=arm64
file "$tmp/arm64/usr/local/bin/ankle-fw" | grep -q 'ARM aarch64' || fail "ARCH=arm64 installed $(file -b "$tmp/arm64/usr/local/bin/ankle-fw")"
file -L "$tmp/arm64/usr/local/lib/libankle.so.1" | grep -q 'shared object, ARM aarch64' ||
    fail "ARCH=arm64 installed libankle $(file -b "$tmp/arm64/usr/local/lib/libankle.so.1")"
echo "make install: ok (PREFIX /usr/local and /usr, ARCH=arm64, PYTHON_API=no; an edited /etc file kept; the installed ankle_ctl loads a profile)"

# ---- 4. make deb ---------------------------------------------------------------------------------
check_deb() { # ARCH BUILD_DIR FILE_WORD
    local arch=$1 b=$2 word=$3 out deb ctl
    out=$(make -s --no-print-directory deb ${arch:+ARCH=$arch} 2>&1) || fail "make deb $arch: $out"
    deb=$(sed -n 's/^deb: \([^ ]*\.deb\) .*/\1/p' <<<"$out")
    arch=${arch:-$(dpkg --print-architecture)}
    [ "$deb" = "$b/ankle-ctl_${here}_$arch.deb" ] && [ -f "$deb" ] || fail "make deb: '$deb', expected $b/ankle-ctl_${here}_$arch.deb"
    ctl=$(dpkg-deb -f "$deb")
    for field in "Package: ankle-ctl" "Version: $here" "Architecture: $arch" "Depends: .*libc6 (>= 2\.[0-9]*)" \
        "Depends: .*libyaml-0-2" "Depends: .*libjansson4" "Depends: .*iproute2" "Maintainer: .*<.*@.*>"; do
        grep -q "^$field" <<<"$ctl" || fail "$deb: no '$field' in: $ctl"
    done
    dpkg-deb --ctrl-tarfile "$deb" | tar -x -C "$tmp" ./conffiles ./postinst ./prerm ./postrm ||
        fail "$deb: control files"
    [ "$(sort "$tmp/conffiles" | tr '\n' ' ')" = "/etc/ankle-ctl/ankle-fw.env /etc/ankle-ctl/can.env /etc/ankle-ctl/device.yaml /etc/ankle-ctl/profile.yaml " ] ||
        fail "$deb: conffiles $(cat "$tmp/conffiles")"
    for s in postinst prerm postrm; do [ -x "$tmp/$s" ] || fail "$deb: $s"; done
    rm -rf "$tmp/x"
    mkdir "$tmp/x"
    dpkg-deb -x "$deb" "$tmp/x"
    for p in ankle-fw ankle-profile ankle-candecode ankle-mitemu ankle-report; do
        file "$tmp/x/usr/bin/$p" | grep -q "$word.*, stripped" || fail "$deb: $p is $(file -b "$tmp/x/usr/bin/$p")"
        [ -s "$tmp/x/usr/share/man/man1/$p.1.gz" ] || fail "$deb: no manual page for $p"
    done
    [ -f "$tmp/x/lib/systemd/system/ankle-fw@.service" ] || fail "$deb: units not in /lib/systemd/system"
    [ ! -e "$tmp/x/usr/local" ] || fail "$deb: files under /usr/local"
    [ -z "$(find "$tmp/x" -name 'libankle*' -o -name ankle_ctl)" ] || fail "$deb: holds the Python API (make deb leaves it out)"
    if command -v lintian >/dev/null; then
        lintian --tag-display-limit 0 "$deb" >"$tmp/lintian" 2>&1
        ! grep -E '^(E|W): ' "$tmp/lintian" || fail "lintian: $deb"
    fi
    echo "make deb ${arch}: ok ($deb)"
}
check_deb "" build x86-64
check_deb arm64 build-arm64 'ARM aarch64'
zcat "$tmp/x/usr/share/man/man1/ankle-fw.1.gz" | grep -q '^\.SH NAME$' || fail "manual page"
command -v lintian >/dev/null && echo "lintian: no error or warning" || echo "lintian: not installed, skipped"
echo "test_install: ok"
