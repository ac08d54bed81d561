#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw's device configuration on the command line: the shipped default
# file is what `config default` prints, `config check`, `show` and `sign`
# do what they say, a hand edit is refused until signed, a bad value is
# refused at its place and leaves the file as it was, and the thresholds
# follow the participant's body mass.
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
fw=build/ankle-fw
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$fw config default | cmp -s - firmware/linux/device.yaml ||
    fail "firmware/linux/device.yaml is not what 'ankle-fw config default' prints"
out=$($fw config check firmware/linux/device.yaml) || fail "the shipped file does not check: $out"
grep -q "ok (default: MIT ak80-9, motor ID 1" <<<"$out" || fail "check: $out"

# a hand edit: a heavier participant
sed 's/body_mass_kg: 72.2/body_mass_kg: 95/' firmware/linux/device.yaml >"$tmp/dev.yaml"
sed -i '/^  load_on_n:/d; /^  load_off_n:/d' "$tmp/dev.yaml"
if $fw config check "$tmp/dev.yaml" 2>"$tmp/err"; then fail "an unsigned edit was accepted"; fi
grep -q "checksum mismatch.*ankle-fw config sign FILE" "$tmp/err" || fail "no sign hint: $(cat "$tmp/err")"
$fw --config "$tmp/dev.yaml" --profile profiles/pow.yaml --can unix:$tmp/none 2>"$tmp/err"
[ $? -eq 1 ] || fail "ankle-fw ran with an unsigned configuration"
out=$($fw config sign "$tmp/dev.yaml") || fail "sign: $out"
grep -q "95.0 kg" <<<"$out" && grep -q "was missing or stale" <<<"$out" || fail "sign said: $out"
head -n 1 "$tmp/dev.yaml" | grep -q "SPDX-License-Identifier" || fail "sign lost the header"
$fw config show "$tmp/dev.yaml" | grep -q "  load_on_n: 197.3" || fail "load_on_n did not follow 95 kg"

# a bad value: refused at its place, the file untouched
cp "$tmp/dev.yaml" "$tmp/keep.yaml"
sed -i 's/ratio: 8/ratio: -8/' "$tmp/dev.yaml"
if $fw config sign "$tmp/dev.yaml" 2>"$tmp/err"; then fail "a negative ratio was signed"; fi
grep -Eq "dev.yaml:[0-9]+:[0-9]+: error: ratio must be in" "$tmp/err" || fail "ratio: $(cat "$tmp/err")"
sed -i 's/ratio: -8/ratio: 8/' "$tmp/dev.yaml"
cmp -s "$tmp/dev.yaml" "$tmp/keep.yaml" || fail "a refused sign changed the file"

# a half-written copy is refused at every cut (here: inside the checksum line)
head -c -5 firmware/linux/device.yaml >"$tmp/cut.yaml"
if $fw config check "$tmp/cut.yaml" 2>/dev/null; then fail "a cut file checked"; fi
# command-line overrides are named
$fw --config firmware/linux/device.yaml --profile profiles/pow.yaml --rate 500 --ratio 9 \
    --can unix:$tmp/none 2>"$tmp/err"
grep -q "note: a value from the command line overrides firmware/linux/device.yaml" "$tmp/err" ||
    fail "no override note: $(cat "$tmp/err")"
$fw config 2>/dev/null; [ $? -eq 2 ] || fail "config without an action must exit 2"
$fw frobnicate 2>/dev/null; [ $? -eq 2 ] || fail "an unknown command must exit 2"
$fw --version | grep -Eq '^ankle-fw .+' || fail "--version"
echo "test_ankle_fw_config: ok"
