#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# TEST ONLY (tests/vm/pkg_in_vm.sh, never packaged): stands in for
# `ankle-fw selfcheck --config FILE --can IFACE` while that command is not
# built, with its contract: exit 0 when the drive answers, 5 when it does
# not. It runs the firmware in STANDBY until the drive is calibrated (then
# stops it) or bring-up fails (the 2 s timeout, ankle-fw exit 4); --duration
# 3 bounds the run. The package test installs it through a drop-in in /run
# only when `ankle-fw selfcheck` says it is not built yet, and says so.
[ $# -eq 4 ] && [ "$1" = --config ] && [ "$3" = --can ] ||
    { echo "usage: $0 --config FILE --can IFACE" >&2; exit 2; }
err=$(mktemp)
trap 'rm -f "$err"' EXIT
ankle-fw run --config "$2" --can "$4" --profile /etc/ankle-ctl/profile.yaml --duration 3 2>"$err" >/dev/null &
fw=$!
while kill -0 $fw 2>/dev/null && ! grep -q 'CALIBRATE -> STANDBY' "$err"; do sleep 0.05; done
kill -TERM $fw 2>/dev/null
wait $fw
rc=$?
out=$(cat "$err")
printf '%s\n' "$out" | grep -E ' -> |bring-up' | sed 's/^/selfcheck stand-in: /'
if [ $rc -eq 0 ] && printf '%s\n' "$out" | grep -q 'CALIBRATE -> STANDBY'; then
    echo "selfcheck stand-in: PASS the drive answers"
    exit 0
fi
echo "selfcheck stand-in: FAIL the drive did not come up (ankle-fw exit $rc)"
exit 5
