#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Run test binaries and test scripts, TEST_JOBS at a time (default: the
# machine's cores), each with its wall time and at most TEST_TIMEOUT seconds
# (default 1800); then every failure's output and one summary line that CI
# reads.
#
# A script whose first lines carry the mark `# run-tests: one-lane` shares
# something with the others so marked (the VM tooling and its image cache,
# make's outputs in build/, build-arm64/, build/compare): those run one after
# another, in their order here, in one lane; every other test runs beside
# them. A test's result never depends on which lane ran it.
# Usage: tools/run-tests.sh BIN... [-- SCRIPT...]
set -u
jobs=${TEST_JOBS:-$(nproc 2>/dev/null || echo 1)}
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "run-tests: TEST_JOBS must be a positive integer, got '$jobs'" >&2; exit 2; }
ONE_LANE_MARK='^# run-tests: one-lane$'

names=() cmds=() one_lane=()
scripts=0
for arg in "$@"; do
    if [ "$arg" = "--" ]; then scripts=1; continue; fi
    names+=("$arg")
    if [ $scripts -eq 1 ]; then
        cmds+=("bash")
        if head -n 30 "$arg" 2>/dev/null | grep -q "$ONE_LANE_MARK"; then one_lane+=(1); else one_lane+=(0); fi
    else
        cmds+=("")
        one_lane+=(0)
    fi
done

timeout_s=${TEST_TIMEOUT:-1800}
[[ "$timeout_s" =~ ^[1-9][0-9]*$ ]] || { echo "run-tests: TEST_TIMEOUT must be a positive integer, got '$timeout_s'" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# stopped: the workers and their tests stop too (a test's timeout passes
# the signal on to everything the test started)
stop() {
    trap - INT TERM
    local w
    for w in $(jobs -p); do pkill -TERM -P "$w" 2>/dev/null; kill "$w" 2>/dev/null; done
    wait
    exit 130
}
trap stop INT TERM

# test i: its output in $work/i.log, its PASS/FAIL line in $work/i.line
run_one() {
    local i=$1 t0=$SECONDS verdict
    local rc=0
    timeout "$timeout_s" ${cmds[i]:+"${cmds[i]}"} "${names[i]}" >"$work/$i.log" 2>&1 </dev/null || rc=$?
    if [ $rc -eq 0 ]; then verdict=PASS; else verdict=FAIL; fi
    [ $rc -ne 124 ] || echo "run-tests: stopped after TEST_TIMEOUT=$timeout_s s" >>"$work/$i.log"
    echo "$verdict ${names[i]} ($((SECONDS - t0)) s)" | tee "$work/$i.line"
}

# the next test of the shared queue (every test not in the one lane), or none
next_free() {
    local i
    exec 9>>"$work/queue.lock" && flock 9 || return 1
    if [ -e "$work/queue" ]; then i=$(cat "$work/queue") || return 1; else i=0; fi
    while [ "$i" -lt ${#names[@]} ] && [ "${one_lane[i]}" -eq 1 ]; do i=$((i + 1)); done
    echo $((i + 1)) >"$work/queue" || return 1
    exec 9>&-
    [ "$i" -lt ${#names[@]} ] && echo "$i"
}

worker() { # FIRST_LANE: 1 runs the one-lane tests first
    if [ "$1" -eq 1 ]; then
        for i in "${!names[@]}"; do [ "${one_lane[i]}" -eq 0 ] || run_one "$i"; done
    fi
    local i
    while i=$(next_free); do run_one "$i"; done
}

echo "run-tests: ${#names[@]} tests, $jobs at a time"
# the workers run in the background, so a signal reaches stop() at once
if [ "$jobs" -eq 1 ]; then
    for i in "${!names[@]}"; do run_one "$i"; done &
else
    worker 1 &
    for ((w = 1; w < jobs; w++)); do worker 0 & done
fi
wait

passed=0 failed=0 failures=()
for i in "${!names[@]}"; do
    if grep -q '^PASS ' "$work/$i.line" 2>/dev/null; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        failures+=("${names[i]}")
        echo
        echo "---- output of ${names[i]}:"
        sed 's/^/    /' "$work/$i.log" 2>/dev/null
    fi
done
echo
[ $failed -eq 0 ] || echo "failed: ${failures[*]}"
echo "tests: $passed passed, $failed failed"
[ $failed -eq 0 ]
