#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-sil from the command line: results that cannot be written are errors
# naming what failed (stdout and every --out file).
set -euo pipefail
cd "$(dirname "$0")/../.."
sil=build/ankle-sil
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
bench=(--plant bench --duration 1)

# ---- results that cannot be written ----------------------------------------
for mode in --json ""; do
    # shellcheck disable=SC2086 # $mode is empty or one word
    if $sil "${bench[@]}" $mode >/dev/full 2>"$tmp/err"; then fail "stdout to /dev/full ($mode): exit 0"; fi
    grep -q 'ankle-sil: cannot write standard output' "$tmp/err" ||
        fail "stdout to /dev/full ($mode): $(cat "$tmp/err")"
done

touch "$tmp/file"
if $sil "${bench[@]}" --out "$tmp/file/sub" 2>"$tmp/err"; then fail "--out under a regular file: exit 0"; fi
grep -qF "$tmp/file/sub" "$tmp/err" || fail "--out under a regular file: $(cat "$tmp/err")"

# every file of --out, on a full device or not creatable: the message names it
for f in log.csv can.log report.svg walker.svg walker.csv; do
    for how in full dir; do
        d="$tmp/out-$how-${f%.*}-${f#*.}"
        mkdir -p "$d"
        if [ $how = full ]; then ln -s /dev/full "$d/$f"; else mkdir "$d/$f"; fi
        if $sil --plant walker --duration 1 --out "$d" >/dev/null 2>"$tmp/err"; then
            fail "--out with $f on $how: exit 0"
        fi
        grep -qF "cannot write $d/$f: " "$tmp/err" || fail "--out with $f on $how: $(cat "$tmp/err")"
    done
done

echo "test_ankle_sil: ok"
