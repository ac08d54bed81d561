#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One command-line grammar for every program the Makefile builds: -h and
# --help print the usage on stdout and exit 0, --version prints "NAME
# VERSION" (the same version in all of them) and exits 0, an unknown option
# exits 2 naming it on stderr with nothing on stdout.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
fail() {
    echo "FAIL: $*" >&2
    exit 1
}
programs=$(make -s --no-print-directory -f Makefile -f - print-programs <<<'print-programs: ; @echo $(PROGRAMS)')
[ -n "$programs" ] || fail "no PROGRAMS in the Makefile"
version=
n=0
for p in $programs; do
    bin=build/$p
    [ -x "$bin" ] || fail "$bin is not built"
    for h in -h --help; do
        out=$(timeout 10 "$bin" $h 2>&1 >/dev/null) || fail "$p $h: exit $?"
        [ -z "$out" ] || fail "$p $h wrote to stderr: $out"
        timeout 10 "$bin" $h | head -n 1 | grep -q "^usage: $p" || fail "$p $h: no 'usage: $p' line"
        timeout 10 "$bin" $h | grep -q "^Exit status: 0 " || fail "$p $h: no 'Exit status:' line"
    done
    v=$(timeout 10 "$bin" --version) || fail "$p --version: exit $?"
    [[ "$v" =~ ^$p\ ([^ ]+)$ ]] || fail "$p --version printed '$v'"
    [ -z "$version" ] && version=${BASH_REMATCH[1]}
    [ "${BASH_REMATCH[1]}" = "$version" ] || fail "$p is version ${BASH_REMATCH[1]}, the others $version"
    [ "$version" != unknown ] || fail "$p: version unknown"
    err=$(timeout 10 "$bin" --no-such-option 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] || fail "$p --no-such-option: exit $rc"
    grep -q -- '--no-such-option' <<<"$err" || fail "$p: the refusal does not name the option: $err"
    [ -z "$(timeout 10 "$bin" --no-such-option 2>/dev/null)" ] || fail "$p --no-such-option wrote to stdout"
    n=$((n + 1))
done
# the version in what they write: ankle-sil's JSON, summary.json and CSV header, the report
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
build/ankle-sil --duration 1 --json --out "$tmp/run" >"$tmp/run.json" || fail "ankle-sil"
for j in "$tmp/run.json" "$tmp/run/summary.json"; do
    [ "$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["version"])' "$j")" = "$version" ] ||
        fail "$j: no version $version"
done
head -n 1 "$tmp/run/log.csv" | grep -q "^# ankle-ctl $version, ankle-sil," || fail "log.csv: $(head -n 1 "$tmp/run/log.csv")"
grep -q "ankle-ctl $version" "$tmp/run/report.svg" || fail "report.svg names no version"
# shipped files beside the program, not in the working directory; a profile
# without its own walker set is said out loud
root=$PWD
(cd "$tmp" && "$root/build/ankle-sil" --duration 1 --json >"$tmp/elsewhere.json" 2>"$tmp/elsewhere.err") ||
    fail "ankle-sil from another folder: $(cat "$tmp/elsewhere.err")"
grep -q "\"profile\": \"$root/profiles/pow.yaml\"" "$tmp/elsewhere.json" || fail "default profile: $(cat "$tmp/elsewhere.json")"
grep -q "\"walker_params\": \"$root/sim_plant/walker/params/walker_pow.yaml\"" "$tmp/elsewhere.json" ||
    fail "default walker set: $(cat "$tmp/elsewhere.json")"
[ ! -s "$tmp/elsewhere.err" ] || fail "a note for a profile with its own set: $(cat "$tmp/elsewhere.err")"
cp profiles/mc.yaml "$tmp/mine.yaml"
build/ankle-sil --profile "$tmp/mine.yaml" --duration 1 >/dev/null 2>"$tmp/mine.err" || fail "mine.yaml"
grep -q "^ankle-sil: note: no walker set for profile $tmp/mine.yaml (no sim_plant/walker/params/walker_mine.yaml beside the program): the patient walks with POW's reflexes" "$tmp/mine.err" ||
    fail "no note for a profile without a walker set: $(cat "$tmp/mine.err")"
# a progress line on a terminal only (script(1) gives it one)
script -qec "build/ankle-sil --duration 400 --plant walker >/dev/null" "$tmp/tty.log" >/dev/null 2>&1 ||
    fail "ankle-sil under script"
grep -aq 'ankle-sil: [0-9.]* of 400.0 s simulated ([0-9]* %)' "$tmp/tty.log" || fail "no progress line on a terminal"
build/ankle-sil --duration 400 >/dev/null 2>"$tmp/file.err" || fail "ankle-sil to a file"
[ ! -s "$tmp/file.err" ] || fail "progress written to a file: $(head -c 200 "$tmp/file.err")"
echo "test_cli_grammar: ok ($n programs, version $version, also in the JSON, the CSV and the report)"
