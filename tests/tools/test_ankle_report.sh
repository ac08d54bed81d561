#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run-tests: one-lane
# ankle-report: two SIL runs side by side (their --out folders), a SIL run
# with a fault, and a trial's telemetry from ankle-fw against the drive
# emulator; what it draws is checked against what the runs say of
# themselves (summary.json, the CSV), and every bad input is refused with
# its place.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d)
emu=
trap 'kill $emu 2>/dev/null; rm -rf "$tmp"' EXIT
fail() {
    echo "FAIL: $*" >&2
    exit 1
}
texts() { grep -o '<text[^>]*>[^<]*</text>' "$1" | sed 's/<[^>]*>//g'; } # SVG -> its words
json() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; exit !(d <= tol && -d <= tol) }'; }

build/ankle-sil --duration 14 --out "$tmp/pow" >/dev/null || fail "ankle-sil POW"
build/ankle-sil --profile profiles/pass.yaml --duration 14 --out "$tmp/pass" >/dev/null ||
    fail "ankle-sil PASS"

# ---- two runs side by side -------------------------------------------------------------
out=$(build/ankle-report "$tmp/pow" "$tmp/pass" -o "$tmp/r.svg" --html "$tmp/r.html" \
    --torque-limit 140 2>&1) || fail "two runs: $out"
texts "$tmp/r.svg" >"$tmp/r.txt"
[ "$(grep -c '^gait cycle, heel strike to heel strike (%)$' "$tmp/r.txt")" = 3 ] || fail "not 3 gait panels"
for w in 'ankle torque, plantarflexion + (N\*m)' 'ankle angle, plantarflexion + (deg)' \
    'ankle power, generation + (W)' 'able-bodied mean +- 1 SD' 'torque limit +-140 N\*m' \
    '^ankle-report: pow vs pass$' "^the profile's torque, plantarflexion + (N\*m)$" "^pow: 'POW'$" \
    "^pass: 'PASS'$"; do
    grep -q "$w" "$tmp/r.txt" || fail "no '$w' in the SVG"
done
# n in the legend = the strides counted in the table; SIL's own figures agree
n=$(sed -n 's/^pow (n = \([0-9]*\))$/\1/p' "$tmp/r.txt" | head -n 1)
[ -n "$n" ] && [ "$n" -ge 8 ] || fail "pow: n = '$n' strides in 14 s"
grep -A1 '^strides counted$' "$tmp/r.txt" | tail -n 1 | grep -qx "$n" || fail "legend n $n != table"
stride=$(grep -A1 '^stride time (s)$' "$tmp/r.txt" | tail -n 1 | awk '{print $1}')
near "$stride" "$(json "$tmp/pow/summary.json" "['stride_time_s']")" 0.05 ||
    fail "stride time $stride vs summary $(json "$tmp/pow/summary.json" "['stride_time_s']")"
peak=$(grep -A1 '^peak plantarflexion torque (N\*m)$' "$tmp/r.txt" | tail -n 1 | awk '{print $1}')
speak=$(json "$tmp/pow/summary.json" "['peak_torque_nm']")
awk -v m="$peak" -v s="$speak" 'BEGIN { exit !(m <= s + 0.01 && m >= 0.85 * s) }' ||
    fail "mean per-stride peak $peak vs the run's peak $speak"
# the second run's difference is its value minus the first's
grep -A2 '^positive work per stride (J)$' "$tmp/r.txt" | tail -n 2 >"$tmp/work"
a=$(sed -n 1p "$tmp/work" | awk '{print $1}')
b=$(sed -n 2p "$tmp/work" | awk '{print $1}')
diff=$(sed -n 2p "$tmp/work" | sed 's/.*(\([-+][0-9.]*\))$/\1/')
near "$diff" "$(awk -v a="$a" -v b="$b" 'BEGIN { print b - a }')" 0.011 || fail "difference $diff != $b - $a"
awk -v a="$a" -v b="$b" 'BEGIN { exit !(a > 2 * b) }' || fail "POW's positive work $a J not above twice PASS's $b J"
# toe-off marks (one per run and panel), limit lines, the walker's measures from summary.json
[ "$(grep -c 'stroke-dasharray="3 3"' "$tmp/r.svg")" = 6 ] || fail "not 6 toe-off lines"
[ "$(grep -c 'stroke-dasharray="8 4"' "$tmp/r.svg")" = 2 ] || fail "not 2 limit lines"
speed=$(grep -A1 '^walking speed (m/s)$' "$tmp/r.txt" | tail -n 1)
near "$speed" "$(json "$tmp/pow/summary.json" "['walking_speed_m_s']")" 0.006 || fail "speed $speed"
# the HTML page: the same SVG inline, the table, nothing to run or fetch
head -n 1 "$tmp/r.html" | grep -qx '<!DOCTYPE html>' || fail "html: no doctype"
[ "$(grep -c '<svg ' "$tmp/r.html")" = 1 ] && [ "$(grep -c '<table>' "$tmp/r.html")" = 1 ] ||
    fail "html: not one svg and one table"
grep -Eq '<script|src=|href=|<\?xml' "$tmp/r.html" && fail "html: a script, a fetch or an XML declaration"
grep -q "<td>strides counted</td><td>$n</td>" "$tmp/r.html" || fail "html: the table's strides"

# ---- the page in a browser: Debian's chromium, headless, a screenshot ---------------------------
# Chromium writes the page's console messages to stderr as "CONSOLE(...)"
# lines; a page with a script error shows that the check sees them.
shot() { # HTML PNG: the screenshot; its console lines in PNG.console
    timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars \
        --user-data-dir="$tmp/chromium" --window-size=1100,2400 --enable-logging=stderr --v=0 \
        --screenshot="$2" "file://$1" >"$2.log" 2>&1 || fail "chromium: $(tail -n 3 "$2.log")"
    grep -a 'CONSOLE' "$2.log" >"$2.console"
}
printf '<!DOCTYPE html><html><body><script>undefined_function();</script></body></html>\n' >"$tmp/broken.html"
shot "$tmp/broken.html" "$tmp/broken.png"
grep -q 'undefined_function' "$tmp/broken.png.console" || fail "the console check sees no error on a broken page"
shot "$tmp/r.html" "$tmp/r.png"
[ ! -s "$tmp/r.png.console" ] || fail "the report's page logged: $(cat "$tmp/r.png.console")"
read -r w h blue red < <(/usr/bin/python3 tests/tools/png_colours.py "$tmp/r.png" 1f77b4 d62728)
[ "$w" = 1100 ] && [ "$h" = 2400 ] || fail "screenshot ${w}x$h"
[ "$blue" -gt 2000 ] && [ "$red" -gt 2000 ] || fail "the runs' colours: $blue pow, $red pass pixels"
[ -n "${ANKLE_REPORT_SHOT:-}" ] && cp "$tmp/r.png" "$ANKLE_REPORT_SHOT"

# ---- per kilogram --------------------------------------------------------------------------
build/ankle-report "$tmp/pow" -o "$tmp/kg.svg" --per-kg >/dev/null || fail "--per-kg"
kg=$(texts "$tmp/kg.svg" | grep -A1 '^peak plantarflexion torque (N\*m/kg)$' | tail -n 1 | awk '{print $1}')
near "$kg" "$(awk -v p="$peak" 'BEGIN { print p / 72.2 }')" 0.006 || fail "per kg: $kg vs $peak / 72.2"
texts "$tmp/kg.svg" | grep -q 'ankle power, generation + (W/kg)' || fail "per kg: the power axis"

# ---- a fault: the time around it --------------------------------------------------------------
build/ankle-sil --duration 9 --fault driver-silent@6 --fault profile-swap@3=profiles/mc.yaml \
    --out "$tmp/silent" >/dev/null || [ $? -eq 3 ] || fail "the fault run's exit status"
build/ankle-report "$tmp/silent" -o "$tmp/f.svg" >/dev/null || fail "fault run"
line=$(texts "$tmp/f.svg" | grep '^pow: fault ')
[ "$(texts "$tmp/f.svg" | grep -c '^pow: fault ')" = 1 ] || fail "not one fault panel: $(texts "$tmp/f.svg" | grep fault)"
t=$(sed -n 's/.*fault stale_driver at \([0-9.]*\) s, state FAULT after \([0-9]*\) ms$/\1/p' <<<"$line")
ms=$(json "$tmp/silent/summary.json" "['time_to_safe_ms'][0]['ms']")
awk -v t="$t" -v ms="$ms" 'BEGIN { exit !(t >= 6.0 && t <= 6.0 + ms / 1000 + 0.002) }' ||
    fail "fault at '$t' s, the SIL says safe $ms ms after 6 s: $line"
grep -A1 '^faults latched$' <(texts "$tmp/f.svg") | tail -n 1 | grep -qx 1 || fail "faults latched != 1"
# what the run injected, from its summary: the swap and the silent drive, each with its view
texts "$tmp/f.svg" | grep -q '^pow: injected profile-swap at 3.000 s$' || fail "no view of the profile swap"
texts "$tmp/f.svg" | grep -Eq '^pow: injected driver-silent at 6.000 s, state FAULT after [0-9] ms$' ||
    fail "no view of the injected silent drive"
# no stride with the fault in it counts: at most the 5 whole strides before 6 s
counted=$(texts "$tmp/f.svg" | grep -A1 '^strides counted$' | tail -n 1)
rejected=$(texts "$tmp/f.svg" | grep -A1 '^strides rejected' | tail -n 1)
[ "$counted" -ge 3 ] && [ "$counted" -le 5 ] && [ "$rejected" -ge 1 ] ||
    fail "fault run: $counted strides counted, $rejected rejected"

# ---- a trial's telemetry: ankle-fw against the drive emulator -----------------------------------
build/ankle-mitemu --can "unix:$tmp/bus" --duration 20 >/dev/null 2>&1 &
emu=$!
for _ in $(seq 50); do [ -S "$tmp/bus" ] && break; sleep 0.1; done
build/ankle-fw run --can "unix:$tmp/bus" --profile profiles/pow.yaml --activate --duration 4 \
    --telemetry "$tmp/trial.csv" >/dev/null 2>"$tmp/trial.err"
v=$(build/ankle-fw --version | cut -d' ' -f2)
head -n 1 "$tmp/trial.err" | grep -q "^ankle-fw $v: configuration 'default', profile profiles/pow.yaml ('POW'), MIT ak80-9" ||
    fail "ankle-fw's log does not start with its version: $(head -n 1 "$tmp/trial.err")"
build/ankle-report "$tmp/trial.csv" -o "$tmp/t.svg" --label trial >/dev/null || fail "trial: refused"
rows=$(($(wc -l <"$tmp/trial.csv") - 2))
texts "$tmp/t.svg" | grep -q "^trial: 'POW'$" || fail "trial: the profile its log names is not drawn"
texts "$tmp/t.svg" | grep -Eq "^trial: ankle-fw, configuration 'default' .*, body mass 72.2 kg \(ankle-ctl [^)]*\), [0-9.]+ s, $rows rows," ||
    fail "trial: the head line ($rows rows): $(texts "$tmp/t.svg" | grep '^trial:')"
# one time view per fault onset in the CSV (up to 6; on a loaded machine the
# host loop may miss deadlines and fault: either way the views must match)
onsets=$(awk -F, 'NR > 2 { f = $15 != ""; if (f && !was) n++; was = f } END { print n + 0 }' "$tmp/trial.csv")
views=$(texts "$tmp/t.svg" | grep -c '^trial: fault ')
[ "$views" = "$((onsets > 6 ? 6 : onsets))" ] || fail "trial: $onsets fault onsets, $views views"

# ---- the README's first screen: make compare ------------------------------------------------
out=$(make -s --no-print-directory compare PROFILES="profiles/pow.yaml profiles/mc.yaml" 2>&1) ||
    fail "make compare: $out"
grep -q '^ankle-report: wrote build/compare/report.svg and build/compare/report.html$' <<<"$out" ||
    fail "make compare: $out"
grep -q '<th style="color:#1f77b4">pow</th><th style="color:#d62728">mc (difference to the first)</th>' \
    build/compare/report.html || fail "make compare: the table's runs"

# ---- refused input, each with its place ---------------------------------------------------
expect_refused() { # NAME PATTERN ARGS...
    local name=$1 pat=$2
    shift 2
    out=$(build/ankle-report "$@" -o "$tmp/x.svg" 2>&1)
    rc=$?
    [ $rc -eq 2 ] || fail "$name: exit $rc: $out"
    grep -Eq -- "$pat" <<<"$out" || fail "$name: '$out' does not match '$pat'"
    [ ! -e "$tmp/x.svg" ] || fail "$name: an SVG was left"
}
head -n 200 "$tmp/pow/log.csv" >"$tmp/cut.csv"
sed -n 201p "$tmp/pow/log.csv" | cut -d, -f1-9 >>"$tmp/cut.csv"
expect_refused "cut short" "cut.csv:201: 9 fields, the header has 18 \(a row cut short\?\)" "$tmp/cut.csv"
sed '150s/^\([^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,\)[^,]*/\1x1/' "$tmp/pow/log.csv" >"$tmp/nan.csv"
expect_refused "not a number" "nan.csv:150: angle_deg is not a number: x1" "$tmp/nan.csv"
sed '2s/,load_n,/,load,/' "$tmp/pow/log.csv" >"$tmp/col.csv"
expect_refused "a column missing" "col.csv:2: no column load_n" "$tmp/col.csv"
sed '300s/,ACTIVE,/,WALKING,/' "$tmp/pow/log.csv" >"$tmp/state.csv"
expect_refused "a state" "state.csv:300: unknown state: WALKING" "$tmp/state.csv"
sed '1s/, body mass 72.2 kg//' "$tmp/pow/log.csv" >"$tmp/nomass.csv"
expect_refused "no mass" "nomass.csv: the log names no body mass .*--mass KG" "$tmp/nomass.csv"
build/ankle-report "$tmp/nomass.csv" --mass 80 -o "$tmp/m.svg" >/dev/null || fail "--mass 80 refused"
# a refused drawing removes the file it began, never what is not a regular
# file (-o /dev/null as root would delete /dev/null): here a link to one
ln -s /dev/null "$tmp/null.svg"
build/ankle-report "$tmp/nomass.csv" -o "$tmp/null.svg" >/dev/null 2>&1 && fail "no mass: drawn"
[ -L "$tmp/null.svg" ] || fail "a refused drawing removed the link to /dev/null it wrote to"
sed '400,402d' "$tmp/pow/log.csv" | sed '400s/^[0-9.]*,/0.1,/' >"$tmp/back.csv"
expect_refused "time back" "back.csv:400: t_s does not advance" "$tmp/back.csv"
expect_refused "no file" "cannot read $tmp/none.csv: No such file" "$tmp/none.csv"
mkdir "$tmp/badsum" && cp "$tmp/pow/log.csv" "$tmp/badsum/" && printf '{\n "a": 1,\n' >"$tmp/badsum/summary.json"
expect_refused "summary" "badsum/summary.json:3:[0-9]+: " "$tmp/badsum"
expect_refused "no run" "no run given" --per-kg
expect_refused "unknown option" "unknown option --colour" "$tmp/pow" --colour
expect_refused "mass range" "--mass needs kilograms 20..250, got 7" "$tmp/pow" --mass 7
sed '2s/$/,t_s/; 3,$s/$/,0/' "$tmp/pow/log.csv" >"$tmp/dup.csv"
expect_refused "a column twice" "dup.csv:2: a column twice: t_s" "$tmp/dup.csv"
expect_refused "a path too long" "path too long" "$tmp/$(printf 'p%.0s' $(seq 300)).csv"
# the output over a log it reads: refused before anything is written, the log intact
cp "$tmp/pow/log.csv" "$tmp/keep.csv"
for o in "-o $tmp/keep.csv" "--html $tmp/./keep.csv"; do
    rm -f "$tmp/k.svg"
    build/ankle-report "$tmp/keep.csv" -o "$tmp/k.svg" $o >/dev/null 2>&1 && fail "$o: wrote over its log"
    cmp -s "$tmp/keep.csv" "$tmp/pow/log.csv" || fail "$o: the log was overwritten"
    [ ! -e "$tmp/k.svg" ] || fail "$o: an SVG was written"
done
build/ankle-report "$tmp/pow" -o "$tmp/pow/log.csv" >/dev/null 2>&1 && fail "wrote over a SIL folder's log.csv"
# a trial whose write stopped mid-row (a full disk, a crash): read up to the
# last whole row, the cut one named on stderr
head -c 300000 "$tmp/pow/log.csv" >"$tmp/tail.csv"
out=$(build/ankle-report "$tmp/tail.csv" -o "$tmp/tail.svg" 2>&1) || fail "a cut last row: $out"
whole=$(($(wc -l <"$tmp/tail.csv") - 2))
grep -q "warning: $tmp/tail.csv:$((whole + 3)): the last row is cut short" <<<"$out" || fail "a cut last row: $out"
texts "$tmp/tail.svg" | grep -q " $whole rows," || fail "a cut last row: not $whole rows read"
# a log through Windows (CR LF) reads the same (the device's columns: faults last)
cut -d, -f1-15 "$tmp/pow/log.csv" | sed 's/$/\r/' >"$tmp/crlf.csv"
build/ankle-report "$tmp/crlf.csv" -o "$tmp/crlf.svg" >/dev/null || fail "CR LF refused"
grep -A1 '^strides counted$' <(texts "$tmp/crlf.svg") | tail -n 1 | grep -qx "$n" || fail "CR LF: not $n strides"
# a telemetry row lost at a heel strike: the two strides around it are one
# of twice the length, which must not count (cycle numbers not consecutive)
hs=$(awk -F, 'NR > 2 && $6 == 1 { k++; if (k == 4) { print NR; exit } }' "$tmp/pow/log.csv")
sed "${hs}d" "$tmp/pow/log.csv" >"$tmp/lost.csv"
build/ankle-report "$tmp/lost.csv" -o "$tmp/lost.svg" >/dev/null || fail "a lost row refused"
lost=$(texts "$tmp/lost.svg" | grep -A1 '^strides counted$' | tail -n 1)
[ "$lost" -eq $((n - 2)) ] || fail "a lost heel strike: $lost strides counted, want $((n - 2))"
# --mass is for a log that names none: POW names 72.2 kg, --mass 100 leaves it
kg100=$(build/ankle-report "$tmp/pow" -o "$tmp/kg100.svg" --per-kg --mass 100 >/dev/null &&
    texts "$tmp/kg100.svg" | grep -A1 '^peak plantarflexion torque (N\*m/kg)$' | tail -n 1 | awk '{print $1}')
[ "$kg100" = "$kg" ] || fail "--mass 100 changed a named mass: $kg100 N*m/kg, not $kg"
# whatever bytes a name or the log's first line holds, the SVG is well-formed
# XML; an infinite torque in a fault's time view leaves its scale finite
sed "1s/, ankle-sil/, \x01ankle-sil \xe9/" "$tmp/silent/log.csv" >"$tmp/bytes.csv"
onset=$(awk -F, 'NR > 2 && $15 != "" { print NR; exit }' "$tmp/bytes.csv")
sed -i "${onset}s/^\(\([^,]*,\)\{11\}\)[^,]*/\1inf/" "$tmp/bytes.csv"
build/ankle-report "$tmp/bytes.csv" --label "$(printf 'caf\xe9 \x02')" -o "$tmp/bytes.svg" >/dev/null ||
    fail "bytes refused"
/usr/bin/python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' "$tmp/bytes.svg" ||
    fail "bytes: the SVG is not well-formed XML"
grep -q 'nan' "$tmp/bytes.svg" && fail "inf in a time view: NaN coordinates"
texts "$tmp/bytes.svg" | grep -q ' fault stale_driver at ' || fail "bytes: no fault view"
# a number too large for its decimals is written in %g, not cut to other digits
mkdir "$tmp/big" && cp "$tmp/pow/log.csv" "$tmp/big/"
/usr/bin/python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); j["walking_speed_m_s"] = 1e300; json.dump(j, open(sys.argv[2], "w"))' \
    "$tmp/pow/summary.json" "$tmp/big/summary.json"
build/ankle-report "$tmp/big" -o "$tmp/big.svg" >/dev/null || fail "a big number refused"
grep -A1 '^walking speed (m/s)$' <(texts "$tmp/big.svg") | tail -n 1 | grep -qx '1e+300' ||
    fail "1e300: $(grep -A1 '^walking speed' <(texts "$tmp/big.svg"))"
build/ankle-report --version | grep -Eq '^ankle-report [0-9a-g~+.-]+' || fail "--version"
build/ankle-report -h | grep -q '^usage: ankle-report RUN' || fail "-h"
echo "test_ankle_report: ok ($n strides of POW, fault at $t s, $rows trial rows; screenshot ${w}x$h, $blue/$red pixels of the runs' colours)"
