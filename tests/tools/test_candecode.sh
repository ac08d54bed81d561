#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-candecode on known frames, for both drivers, and on a malformed line.
set -euo pipefail
cd "$(dirname "$0")/../.."
tool=build/ankle-candecode
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$(printf '(0.001000) can0 001#FFFFFFFFFFFFFFFC\n(0.001000) can0 001#7FFF7FF0000007FF\n(0.001200) can0 000#01FFFF7FFFFF2801\n' |
      $tool --driver mit --model ak80-9)
[ "$(echo "$out" | wc -l)" -eq 3 ] || fail "three frames, three lines: $out"
echo "$out" | sed -n 1p | grep -q '"kind": "enter"' || fail "enter"
line2=$(echo "$out" | sed -n 2p)
for field in '"kind": "command"' '"p_des_rad": -0.000190738' '"kp": 0' '"kd": 0' '"t_ff_nm": -0.0043956' '"v_des_rad_s": -0.01221'; do
    echo "$line2" | grep -qF "$field" || fail "command field $field in $line2"
done
line3=$(echo "$out" | sed -n 3p)
for field in '"kind": "reply"' '"id": 1' '"p_rad": 12.5' '"temp_c": 40' '"error": "over_temperature"' '"t_nm": 18'; do
    echo "$line3" | grep -qF "$field" || fail "reply field $field in $line3"
done

out=$(printf '(1.000000) can0 000#0105\n(1.000100) can0 080#\n(1.000200) can0 185#27000A00\n(1.000300) can0 085#3081110000000000\n(1.000400) can0 705#05\n' |
      $tool --driver cia402 --node 5)
echo "$out" | grep -q '"kind": "nmt", "command": 1, "node": 5' || fail "nmt: $out"
echo "$out" | grep -q '"kind": "sync"' || fail "sync"
echo "$out" | grep -q '"state": "operation_enabled", "torque_permille": 10' || fail "tpdo1"
echo "$out" | grep -q '"code": "0x8130"' || fail "emcy"
echo "$out" | grep -q '"kind": "heartbeat", "node": 5, "nmt_state": 5' || fail "heartbeat"

err=$(mktemp)
trap 'rm -f "$err"' EXIT
set +e
printf '(1.000000) can0 001#00\nnot a line\n' | $tool --driver mit >/dev/null 2>"$err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "malformed line: exit $rc"
grep -q '<stdin>:2: error' "$err" || fail "malformed line position"
set +e
$tool --driver can-fd </dev/null >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad --driver"
set -e
echo "test_candecode: ok"
