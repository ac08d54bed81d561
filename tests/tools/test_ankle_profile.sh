#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The ankle-profile command line: exit codes, error format, fmt, plot.
set -euo pipefail
cd "$(dirname "$0")/../.."
tool=build/ankle-profile
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

$tool --help | grep -q 'usage: ankle-profile' || fail "--help"
$tool check profiles/*.yaml >/dev/null || fail "shipped profiles do not check"

# an invalid file: exit 1, FILE:LINE:COL: error: message, and the valid one still reported
sed 's/peak_torque_nm: 140/peak_torque_nm: 400/' profiles/pow.yaml >"$tmp/bad.yaml"
set +e
$tool check profiles/pow.yaml "$tmp/bad.yaml" >"$tmp/out" 2>"$tmp/err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "check of a bad file exited $rc"
grep -qE "^$tmp/bad.yaml:[0-9]+:[0-9]+: error: peak_torque_nm must be in \(0, 150\]" "$tmp/err" ||
    fail "error format: $(cat "$tmp/err")"
grep -q 'profiles/pow.yaml: ok' "$tmp/out" || fail "valid file not reported"
# a higher hardware limit accepts it
$tool --hw-max 500 check "$tmp/bad.yaml" >/dev/null || fail "--hw-max"

# usage errors exit 2
set +e
$tool frobnicate >/dev/null 2>&1; [ $? -eq 2 ] || fail "unknown command"
$tool table profiles/pow.yaml --step 0 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--step 0"
$tool table profiles/pass.yaml --mass 80 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--mass on N*m"
set -e

# the shipped profiles are in canonical form, and fmt rewrites a file into it
for f in profiles/*.yaml; do
    $tool fmt "$f" --stdout | cmp -s - "$f" || fail "$f is not canonical (run ankle-profile fmt)"
done
sed -e 's/kp_nm_per_rad: 50,/kp_nm_per_rad:    50.000,/' profiles/pow.yaml >"$tmp/messy.yaml"
cmp -s "$tmp/messy.yaml" profiles/pow.yaml && fail "sed did not change the file"
$tool fmt "$tmp/messy.yaml"
cmp -s "$tmp/messy.yaml" profiles/pow.yaml || fail "fmt did not restore the canonical form"

# show has units; plot writes a complete SVG with a legend entry per profile
$tool show profiles/pow.yaml | grep -q 'peak_N\*m' || fail "show"
$tool plot profiles/pow.yaml profiles/pass.yaml -o "$tmp/p.svg"
head -c 200 "$tmp/p.svg" | grep -q '<svg' || fail "no svg element"
tail -n 1 "$tmp/p.svg" | grep -q '</svg>' || fail "svg not closed"
grep -q '>POW</text>' "$tmp/p.svg" && grep -q '>PASS</text>' "$tmp/p.svg" || fail "legend"
grep -q 'gait cycle (%)' "$tmp/p.svg" || fail "axis label"
echo "test_ankle_profile: ok"
