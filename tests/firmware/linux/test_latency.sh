#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw latency: it measures every cycle of the run (the histogram file
# holds exactly the cycles it reports, in cyclictest -h's "us count" form),
# its quantiles are ordered, and its verdict follows from its own numbers and
# the configuration: with max_dt_periods 1 no latency is covered (exit 5);
# with the default the verdict agrees with the printed maximum; --cpu N puts
# the measuring thread alone on N and the other threads off it. No check
# depends on how fast this machine is.
set -uo pipefail
cd "$(dirname "$0")/../../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

build/ankle-fw latency --duration 1 --histogram "$tmp/h" >"$tmp/out" 2>&1
rc=$?
cat "$tmp/out"
cycles=$(sed -n 's/^ankle-fw latency: \([0-9]*\) cycles at 1000 Hz.*/\1/p' "$tmp/out")
[ "$cycles" = 1000 ] || fail "cycles: '$cycles'"
sum=$(awk '!/^#/ { n += $2 } END { print n }' "$tmp/h")
[ "$sum" -eq "$cycles" ] || fail "the histogram holds $sum cycles of $cycles"
read -r p50 p99 p999 max < <(sed -n 's/.*p50 \([0-9]*\) us, p99 \([0-9]*\) us, p99.9 \([0-9]*\) us, p99.99 [0-9]* us, max \([0-9]*\) us.*/\1 \2 \3 \4/p' "$tmp/out")
[ -n "$max" ] && [ "$p50" -le "$p99" ] && [ "$p99" -le "$p999" ] && [ "$p999" -le "$max" ] ||
    fail "quantiles out of order: $p50 $p99 $p999 $max"
hmax=$(awk '!/^#/ { m = $1 } END { print m }' "$tmp/h")
[ "$hmax" -eq "$max" ] || [ "$max" -gt 20000 ] || fail "the histogram's last bin $hmax is not the max $max"
if [ "$max" -lt 4000 ]; then want=0; else want=5; fi
[ $rc -eq $want ] || fail "exit $rc with a maximum of $max us against the 4000 us limit"
grep -q "late cycle: max_dt_periods 5 tolerates a wake latency below 4000 us" "$tmp/out" || fail "late-cycle line"

build/ankle-fw config default | sed -e '/^# crc32:/d' -e 's/max_dt_periods: 5/max_dt_periods: 1/' >"$tmp/tight.yaml"
build/ankle-fw config sign "$tmp/tight.yaml" >/dev/null || fail "sign"
build/ankle-fw latency --config "$tmp/tight.yaml" --duration 0.2 >"$tmp/out" 2>&1
rc=$?
[ $rc -eq 5 ] || fail "max_dt_periods 1 covered a latency: exit $rc: $(cat "$tmp/out")"
grep -q "NOT covered" "$tmp/out" && grep -q "suggestion: max_dt_periods" "$tmp/out" || fail "no verdict: $(cat "$tmp/out")"
build/ankle-fw latency --profile profiles/pow.yaml 2>/dev/null && fail "latency took --profile"

# --cpu N: the measuring thread alone on N, the others on the rest (or on N
# when it is the only CPU this process may use)
allowed=$(taskset -pc $$ | sed 's/.*: //')
last=$(tr ',' '\n' <<<"$allowed" | tail -n 1 | sed 's/.*-//')
build/ankle-fw latency --cpu "$last" --duration 3 >"$tmp/out" 2>&1 &
pid=$!
lists=
for _ in $(seq 50); do # until the measuring thread runs (a loaded machine starts it late)
    sleep 0.05
    lists=$(cat /proc/$pid/task/*/status 2>/dev/null | sed -n 's/^Cpus_allowed_list:\t//p' | sort)
    [ "$(wc -l <<<"$lists")" -ge 2 ] && break
done
rc=0; wait $pid || rc=$?
[ $rc -eq 0 ] || [ $rc -eq 5 ] || fail "latency --cpu $last: exit $rc: $(cat "$tmp/out")" # 5: a verdict
[ "$(grep -cx "$last" <<<"$lists")" -ge 1 ] || fail "no thread on CPU $last alone: $lists"
rest=$(grep -vx "$last" <<<"$lists" | sort -u)
if [ "$(nproc)" -gt 1 ]; then
    [ -n "$rest" ] || fail "every thread on CPU $last: $lists"
    while read -r l; do
        python3 -c "import sys; s=set(); [s.update(range(int(a), int(b or a) + 1)) for a, _, b in (p.partition('-') for p in sys.argv[1].split(','))]; sys.exit($last in s)" "$l" ||
            fail "a thread besides the measuring one may run on CPU $last: $l"
    done <<<"$rest"
else
    [ -z "$rest" ] || fail "one CPU, yet threads elsewhere: $lists"
fi
build/ankle-fw latency --cpu 1023 --duration 0.1 >"$tmp/out" 2>&1
[ $? -eq 2 ] && grep -q "not a CPU this process may use" "$tmp/out" || fail "--cpu 1023: $(cat "$tmp/out")"
build/ankle-fw selfcheck --cpu 0 2>/dev/null && fail "selfcheck took --cpu"
echo "test_latency: ok"
