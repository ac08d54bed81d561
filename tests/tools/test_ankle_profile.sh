#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The ankle-profile command line: exit codes, error format, the checksum
# trailer (sign, fmt), atomic rewrites that never lose the user's file,
# checked output, and files that are not regular files.
set -euo pipefail
cd "$(dirname "$0")/../.."
tool=$PWD/build/ankle-profile
tmp=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# CRC-32 (zlib's) of stdin as 8 lowercase hex digits: the gzip trailer holds it
crc32_hex() { gzip -c | tail -c 8 | head -c 4 | od -An -tx1 | awk '{print $4 $3 $2 $1}'; }
# replace the last line of a file (its trailer) with a valid trailer, bypassing the tool
resign() { head -n -1 "$1" >"$1.body"; { cat "$1.body"; printf '# crc32: %s\n' "$(crc32_hex <"$1.body")"; } >"$1"; rm "$1.body"; }
# DIR extended with directories named x... to exactly LEN characters (each name <= 150)
grow() {
    local d=$1 len=$2 rem n
    while [ ${#d} -lt "$len" ]; do
        rem=$((len - ${#d}))
        if [ $rem -gt 250 ]; then n=150; else n=$((rem - 1)); fi
        d=$d/$(head -c $n /dev/zero | tr '\0' x)
    done
    echo "$d"
}
expect_rc() { local want=$1; shift; local rc=0; "$@" || rc=$?; [ $rc -eq "$want" ] || fail "$* exited $rc, want $want"; }

$tool --help | grep -q 'usage: ankle-profile' || fail "--help"
$tool check profiles/*.yaml >/dev/null || fail "shipped profiles do not check"

# an invalid (but signed) file: exit 1, FILE:LINE:COL: error: message, and the valid one still reported
sed 's/peak_torque_nm: 140/peak_torque_nm: 400/' profiles/pow.yaml >"$tmp/bad.yaml"
resign "$tmp/bad.yaml"
rc=0; $tool check profiles/pow.yaml "$tmp/bad.yaml" >"$tmp/out" 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] || fail "check of a bad file exited $rc"
grep -qE "^$tmp/bad.yaml:[0-9]+:[0-9]+: error: peak_torque_nm must be in \(0, 150\]" "$tmp/err" ||
    fail "error format: $(cat "$tmp/err")"
grep -q 'profiles/pow.yaml: ok' "$tmp/out" || fail "valid file not reported"
# a higher hardware limit accepts it
$tool --hw-max 500 check "$tmp/bad.yaml" >/dev/null || fail "--hw-max"

# usage errors exit 2
expect_rc 2 $tool frobnicate >/dev/null 2>&1
expect_rc 2 $tool table profiles/pow.yaml --step 0 >/dev/null 2>&1
expect_rc 2 $tool table profiles/pass.yaml --mass 80 >/dev/null 2>&1
expect_rc 2 $tool sign >/dev/null 2>&1

# the shipped profiles are canonical and signed: fmt writes them back byte for byte
for f in profiles/*.yaml; do
    $tool fmt "$f" --stdout | cmp -s - "$f" || fail "$f is not canonical (run ankle-profile fmt)"
    tail -n 1 "$f" | grep -qE '^# crc32: [0-9a-f]{8}$' || fail "$f has no checksum line"
done
cp profiles/pow.yaml "$tmp/pow.yaml"
$tool fmt "$tmp/pow.yaml"
cmp -s "$tmp/pow.yaml" profiles/pow.yaml || fail "fmt changed a canonical file"

# a hand edit: check and fmt refuse it (stale checksum) and say what to do; sign fixes it
sed -e 's/kp_nm_per_rad: 50,/kp_nm_per_rad:    50.000,/' profiles/pow.yaml >"$tmp/messy.yaml"
cmp -s "$tmp/messy.yaml" profiles/pow.yaml && fail "sed did not change the file"
cp "$tmp/messy.yaml" "$tmp/messy.orig"
for cmd in check fmt; do
    rc=0; $tool $cmd "$tmp/messy.yaml" >/dev/null 2>"$tmp/err" || rc=$?
    [ $rc -eq 1 ] || fail "$cmd of a stale file exited $rc"
    grep -q "^$tmp/messy.yaml:32:1: error: checksum mismatch.*if you edited the file by hand, check it and run \`ankle-profile sign FILE\`" "$tmp/err" ||
        fail "$cmd of a stale file: $(cat "$tmp/err")"
done
cmp -s "$tmp/messy.yaml" "$tmp/messy.orig" || fail "a refused fmt changed the file"
$tool sign "$tmp/messy.yaml" >"$tmp/out"
grep -qx "$tmp/messy.yaml: signed \"POW\", mode powered, peak torque limit 140 N\*m, angle limits -30..35 deg; the checksum was wrong (the content changed after it was signed)" "$tmp/out" ||
    fail "sign output: $(cat "$tmp/out")"
cmp -s "$tmp/messy.yaml" profiles/pow.yaml || fail "sign did not restore the canonical form"
# an unsigned file (the checksum line missing): refused with the hint, sign says it was missing
head -n -1 profiles/pass.yaml >"$tmp/unsigned.yaml"
rc=0; $tool show "$tmp/unsigned.yaml" >/dev/null 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && grep -q "^$tmp/unsigned.yaml:28:1: error: no checksum.*ankle-profile sign FILE" "$tmp/err" ||
    fail "unsigned: $(cat "$tmp/err")"
$tool sign "$tmp/unsigned.yaml" | grep -q '"PASS", mode passive, peak torque limit 150 N\*m, angle limits -30..35 deg; the checksum was missing$' ||
    fail "sign of an unsigned file"
cmp -s "$tmp/unsigned.yaml" profiles/pass.yaml || fail "sign of an unsigned file: not the canonical file"
$tool sign "$tmp/unsigned.yaml" | grep -q 'the checksum was valid$' || fail "sign of a signed file"
# sign still validates everything else
sed 's/mode: passive/mode: turbo/' "$tmp/unsigned.yaml" >"$tmp/turbo.yaml"
cp "$tmp/turbo.yaml" "$tmp/turbo.orig"
expect_rc 1 $tool sign "$tmp/turbo.yaml" 2>/dev/null
cmp -s "$tmp/turbo.yaml" "$tmp/turbo.orig" || fail "sign rewrote an invalid file"
# a half-written file is refused at every cut (all cuts: tests/firmware/host/test_profile_yaml.c)
for cut in 1 2 19 20 100; do
    head -c -$cut profiles/irjl.yaml >"$tmp/cut.yaml"
    expect_rc 1 $tool check "$tmp/cut.yaml" 2>/dev/null
done

# fmt and sign keep the leading comment lines byte for byte, whatever their length
{
    printf '# %05000d\n' 0
    printf '# %s\n' "$(head -c 3000 /dev/zero | tr '\0' 'x')"
    printf '#\n#\t tab and trailing space \n# \xc3\xa9t\xc3\xa9\n'
    tail -n +3 profiles/pow.yaml
} >"$tmp/long.yaml"
resign "$tmp/long.yaml"
head -n 5 "$tmp/long.yaml" >"$tmp/long.head"
[ "$(wc -c <"$tmp/long.head")" -gt 8000 ] || fail "the long header is not long"
$tool fmt "$tmp/long.yaml"
head -n 5 "$tmp/long.yaml" | cmp -s - "$tmp/long.head" || fail "fmt changed the header comments"
$tool check "$tmp/long.yaml" >/dev/null || fail "fmt output does not check"
$tool sign "$tmp/long.yaml" >/dev/null
head -n 5 "$tmp/long.yaml" | cmp -s - "$tmp/long.head" || fail "sign changed the header comments"
$tool fmt --stdout "$tmp/long.yaml" | cmp -s - "$tmp/long.yaml" || fail "fmt --stdout differs"

# mode bits and symbolic links survive a rewrite; no temporary file is left
cp profiles/pow.yaml "$tmp/mode.yaml"
chmod 0640 "$tmp/mode.yaml"
$tool fmt "$tmp/mode.yaml"
[ "$(stat -c %a "$tmp/mode.yaml")" = 640 ] || fail "fmt changed the mode to $(stat -c %a "$tmp/mode.yaml")"
ln -s mode.yaml "$tmp/link.yaml"
$tool sign "$tmp/link.yaml" >/dev/null
[ -L "$tmp/link.yaml" ] || fail "sign replaced the symbolic link"
ls -a "$tmp" | grep -q '^\.ankle-' && fail "a temporary file was left"

# a long path, close to PATH_MAX (4096): fmt and sign work and never touch another file
long=$(grow "$tmp" 3800)
mkdir -p "$long"
name=$(head -c 200 /dev/zero | tr '\0' 'p').yaml
cp profiles/pow.yaml "$long/$name"
$tool fmt "$long/$name" || fail "fmt of a long path"
$tool sign "$long/$name" >/dev/null || fail "sign of a long path"
cmp -s "$long/$name" profiles/pow.yaml || fail "long path: wrong content"
[ "$(ls -A "$long")" = "$name" ] || fail "long path: other files in the directory: $(ls -A "$long")"
# the longest path the kernel takes (4095 bytes) with a short name: the
# temporary file's path would be too long, so fmt fails and leaves the file
short=$(grow "$long" $((4095 - 4)))
mkdir -p "$short"
cp "$tmp/messy.orig" "$short/p.y"
rc=0; $tool fmt "$short/p.y" 2>/dev/null || rc=$?
[ $rc -eq 1 ] || fail "fmt of a stale file at a long path exited $rc"
cp profiles/pow.yaml "$short/p.y"
rc=0; $tool fmt "$short/p.y" 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && grep -q 'cannot create a temporary file beside .*File name too long; .* is unchanged' "$tmp/err" ||
    fail "fmt of a 4095-byte path: exit $rc, $(cat "$tmp/err")"
cmp -s "$short/p.y" profiles/pow.yaml || fail "a failed fmt changed the file"
[ "$(ls -A "$short")" = p.y ] || fail "a failed fmt left $(ls -A "$short")"

# a write that fails (the file size limit, as a full disk would) leaves the
# file untouched and no temporary file: here at a path of 1023 bytes, where
# the old fixed-size temporary name was the file's own name
mid=$(grow "$tmp/m" $((1023 - 7)))
mkdir -p "$mid"
cp profiles/pow.yaml "$mid/p.yaml"
for cmd in fmt sign; do
    # (messages through a pipe: the size limit applies to files only)
    rc=0; err=$( (trap '' XFSZ; ulimit -f 1; exec $tool $cmd "$mid/p.yaml") 2>&1 >/dev/null) || rc=$?
    [ $rc -eq 1 ] && [[ $err == *"cannot write a new $mid/p.yaml"*"unchanged"* ]] ||
        fail "$cmd with a failing write: exit $rc, $err"
    cmp -s "$mid/p.yaml" profiles/pow.yaml || fail "$cmd with a failing write changed or lost the file"
    [ "$(ls -A "$mid")" = p.yaml ] || fail "$cmd with a failing write left $(ls -A "$mid")"
done

# every output is checked: a full device as standard output is an error
for args in "fmt --stdout profiles/pow.yaml" "show profiles/pow.yaml" "table profiles/pow.yaml" \
    "check profiles/pow.yaml" "sign $tmp/pow.yaml" "--help"; do
    rc=0; $tool $args >/dev/full 2>"$tmp/err" || rc=$?
    [ $rc -eq 1 ] && grep -q 'error writing standard output: No space left on device' "$tmp/err" ||
        fail "$args >/dev/full: exit $rc, $(cat "$tmp/err")"
done
expect_rc 1 $tool plot profiles/pow.yaml -o /dev/full 2>/dev/null
rc=0; build/ankle-fit --help >/dev/full 2>/dev/null || rc=$?
[ $rc -eq 1 ] || fail "ankle-fit --help >/dev/full exited $rc"

# what is not a regular file is named, and never blocks
mkfifo "$tmp/fifo.yaml"
rc=0; timeout 5 $tool check "$tmp/fifo.yaml" 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && grep -q "^$tmp/fifo.yaml: error: is not a regular file (a FIFO)" "$tmp/err" ||
    fail "FIFO: exit $rc, $(cat "$tmp/err")"
rc=0; $tool check profiles 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && grep -q "^profiles: error: is a directory" "$tmp/err" || fail "directory: $(cat "$tmp/err")"
rc=0; $tool check /dev/null 2>"$tmp/err" || rc=$?
[ $rc -eq 1 ] && grep -q "^/dev/null: error: is not a regular file (a character device)" "$tmp/err" ||
    fail "/dev/null: $(cat "$tmp/err")"

# check warns where a valid profile may still hurt, each warning at its node;
# --strict refuses it. The shipped profiles: only PASS, whose PD on the
# able-bodied path runs past its limit.
lint() { # NAME SED-EXPRESSION...: a signed copy of pow.yaml with the edits
    local name=$1
    shift
    sed "$@" profiles/pow.yaml >"$tmp/$name.yaml"
    $tool sign "$tmp/$name.yaml" >/dev/null || fail "sign $name"
    out=$($tool check "$tmp/$name.yaml") || fail "$name: check refused a valid profile: $out"
    if $tool check --strict "$tmp/$name.yaml" >/dev/null; then fail "$name: --strict accepted it"; fi
}
at() { grep -n -- "$2" "$tmp/$1.yaml" | head -n 1 | cut -d: -f1; } # NAME TEXT: its line
lint rad -e 's/angle_max_deg: [0-9.]*/angle_max_deg: 0.61/'
grep -q "^$tmp/rad.yaml:$(at rad 'angle_max_deg: 0.61'):[0-9]*: warning: angle_max_deg 0.61 is under 2 degrees: typed in radians" <<<"$out" ||
    fail "radians: $out"
lint frac -e 's/start_pct: 51.15,/start_pct: 0.5115,/'
grep -q "^$tmp/frac.yaml:$(at frac 'start_pct: 0.5115'):[0-9]*: warning: pattern 9: start_pct 0.5115 .*a fraction typed as a percent" <<<"$out" ||
    fail "fraction: $out"
lint units -e 's/torque_units: N\*m\/kg/torque_units: N*m/' -e '/^body_mass_kg/d'
grep -q "^$tmp/units.yaml:$(at units 'torque_units'):[0-9]*: warning: a powered profile in N\*m whose largest peak is 0.487 N\*m" <<<"$out" ||
    fail "units: $out"
same='{start_pct: 44, rise_pct: 8, fall_pct: 8, peak: 1.5}'
lint sum -e "s/{start_pct: 37.05, [^}]*}/$same/" -e "s/{start_pct: 44, [^}]*}/$same/" \
    -e "s/{start_pct: 51.15, [^}]*}/{start_pct: 44.5, rise_pct: 8, fall_pct: 8, peak: 1.5}/"
grep -q "^$tmp/sum.yaml:$(at sum "$same"):5: warning: the patterns sum to 32[0-9.]* N\*m at 5[0-9.]* % of the cycle, beyond the torque limit +-140 N\*m" <<<"$out" ||
    fail "sum: $out"
[ "$(grep -c 'the same pattern' <<<"$out")" = 2 ] || fail "sum: not 2 overlap warnings: $out"
grep -q ': valid (POW), 3 warnings$' <<<"$out" || fail "sum: the summary line: $out"
out=$($tool check profiles/*.yaml) || fail "the shipped profiles: $out"
[ "$(grep -c ': warning: ' <<<"$out")" = 1 ] && grep -q '^profiles/pass.yaml:[0-9]*:[0-9]*: warning: patterns plus PD on the able-bodied path reach -2[0-9.]* N\*m' <<<"$out" ||
    fail "shipped profiles: $out"
$tool check --strict profiles/pow.yaml >/dev/null || fail "--strict refused POW"
# --strict holds for every FILE wherever it is (after the file too)
if $tool check profiles/pass.yaml --strict >/dev/null; then fail "check FILE --strict accepted PASS"; fi
if $tool check profiles/pow.yaml profiles/pass.yaml --strict >/dev/null; then fail "--strict last accepted PASS"; fi

# show has units; plot writes a complete SVG with a legend entry per profile
$tool show profiles/pow.yaml | grep -q 'peak_N\*m' || fail "show"
$tool plot profiles/pow.yaml profiles/pass.yaml -o "$tmp/p.svg"
head -c 200 "$tmp/p.svg" | grep -q '<svg' || fail "no svg element"
tail -n 1 "$tmp/p.svg" | grep -q '</svg>' || fail "svg not closed"
grep -q '>POW</text>' "$tmp/p.svg" && grep -q '>PASS</text>' "$tmp/p.svg" || fail "legend"
grep -q 'gait cycle (%)' "$tmp/p.svg" || fail "axis label"
# never misleading: each profile's limit as a dashed pair, the curve as the
# firmware commands it (PASS on the able-bodied path runs past -150 N*m:
# clamped, the unclamped curve beside it), the able-bodied toe-off
[ "$(grep -c 'stroke-dasharray="8 4"' "$tmp/p.svg")" = 4 ] || fail "not 2 limit lines per profile"
grep -q '>PASS limit +-150 N\*m</text>' "$tmp/p.svg" && grep -q '>POW limit +-140 N\*m</text>' "$tmp/p.svg" ||
    fail "limit legends"
grep -q '>PASS before the clamp</text>' "$tmp/p.svg" || fail "PASS's clamp not shown"
grep -q '>POW before the clamp</text>' "$tmp/p.svg" && fail "POW is within its limit, yet a clamp is drawn"
grep -q 'able-bodied toe-off' "$tmp/p.svg" || fail "toe-off"
$tool plot profiles/pow.yaml --ff -o "$tmp/ff.svg"
grep -q 'able-bodied mean' "$tmp/ff.svg" && fail "--ff drew the total-moment band against the patterns alone"
$tool plot profiles/pow.yaml --per-kg -o "$tmp/kg.svg"
grep -q 'plantarflexion + (N\*m/kg)' "$tmp/kg.svg" || fail "--per-kg axis"
# per kg, each profile by its own mass: the patterns of POW for 100 kg are POW's
sed -e 's/^body_mass_kg: 72.2/body_mass_kg: 100/' -e 's/^name: "POW"/name: "POW100"/' profiles/pow.yaml >"$tmp/pow100.yaml"
$tool sign "$tmp/pow100.yaml" >/dev/null
$tool plot profiles/pow.yaml "$tmp/pow100.yaml" --ff --per-kg -o "$tmp/kg2.svg"
[ "$(grep -c 'stroke-width="2.0"' "$tmp/kg2.svg")" = 2 ] || fail "--per-kg: not 2 curves"
[ "$(grep 'stroke-width="2.0"' "$tmp/kg2.svg" | sed 's/.*points="\([^"]*\)".*/\1/' | sort -u | wc -l)" = 1 ] ||
    fail "--per-kg: one profile for two masses drawn as two curves"
# to a pipe it is written in place (a regular file is replaced atomically)
$tool plot profiles/pow.yaml profiles/pass.yaml -o /dev/stdout | cmp -s - "$tmp/p.svg" || fail "plot -o /dev/stdout"

# pack: the binary form of firmware/profile_bin.h (584 bytes, "ANKP", the
# CRC-32 of bytes 0..579 in the last 4, little-endian); a profile that does
# not load is not packed and the output is not made
$tool pack profiles/pow.yaml -o "$tmp/pow.bin" | grep -q '^profiles/pow.yaml: packed "POW" into' ||
    fail "pack message"
[ "$(stat -c %s "$tmp/pow.bin")" -eq 584 ] || fail "pack size"
[ "$(head -c 4 "$tmp/pow.bin")" = ANKP ] || fail "pack magic"
[ "$(head -c 580 "$tmp/pow.bin" | crc32_hex)" = "$(tail -c 4 "$tmp/pow.bin" | od -An -tx1 | awk '{print $4 $3 $2 $1}')" ] ||
    fail "pack CRC"
cp profiles/pow.yaml "$tmp/stale.yaml"
sed -i 's/^name: .*/name: "EDITED"/' "$tmp/stale.yaml"
expect_rc 1 $tool pack "$tmp/stale.yaml" -o "$tmp/stale.bin" 2>/dev/null
[ ! -e "$tmp/stale.bin" ] || fail "a profile with a stale checksum was packed"
expect_rc 2 $tool pack profiles/pow.yaml 2>/dev/null
echo "test_ankle_profile: ok"
