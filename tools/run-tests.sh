#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Run test binaries and test scripts, TEST_JOBS at a time (default: the
# machine's cores), each with its wall time; then every failure's output and
# one summary line that CI reads.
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

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# test i: its output in $work/i.log, its PASS/FAIL line in $work/i.line
run_one() {
    local i=$1 t0=$SECONDS verdict
    if ${cmds[i]:+"${cmds[i]}"} "${names[i]}" >"$work/$i.log" 2>&1; then verdict=PASS; else verdict=FAIL; fi
    echo "$verdict ${names[i]} ($((SECONDS - t0)) s)" | tee "$work/$i.line"
}

# the next test of the shared queue (every test not in the one lane), or none
next_free() {
    exec 9>>"$work/queue.lock"
    flock 9
    local i
    i=$(cat "$work/queue" 2>/dev/null || echo 0)
    while [ "$i" -lt ${#names[@]} ] && [ "${one_lane[i]}" -eq 1 ]; do i=$((i + 1)); done
    echo $((i + 1)) >"$work/queue"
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
if [ "$jobs" -eq 1 ]; then
    for i in "${!names[@]}"; do run_one "$i"; done
else
    worker 1 &
    for ((w = 1; w < jobs; w++)); do worker 0 & done
    wait
fi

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
