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
echo "test_cli_grammar: ok ($n programs, version $version, also in the JSON, the CSV and the report)"
