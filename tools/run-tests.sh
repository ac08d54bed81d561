#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Run test binaries and test scripts, each with its wall time; print one
# summary line that CI reads.
# Usage: tools/run-tests.sh BIN... [-- SCRIPT...]
set -u
passed=0
failed=0
failures=()
run() {
    local name=$1; shift
    local log t0=$SECONDS
    log=$(mktemp)
    if "$@" >"$log" 2>&1; then
        passed=$((passed + 1))
        echo "PASS $name ($((SECONDS - t0)) s)"
    else
        failed=$((failed + 1))
        failures+=("$name")
        echo "FAIL $name ($((SECONDS - t0)) s)"
        sed 's/^/    /' "$log"
    fi
    rm -f "$log"
}
scripts=0
for arg in "$@"; do
    if [ "$arg" = "--" ]; then scripts=1; continue; fi
    if [ $scripts -eq 1 ]; then run "$arg" bash "$arg"; else run "$arg" "$arg"; fi
done
echo
[ $failed -eq 0 ] || echo "failed: ${failures[*]}"
echo "tests: $passed passed, $failed failed"
[ $failed -eq 0 ]
