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

tmp=$(mktemp -d)
err=$tmp/err
trap 'rm -rf "$tmp"' EXIT

# candump's interface padding and -x direction, python-can's "%f" seconds,
# remote frames (never decoded, on the command ID too) and error frames
out=$(printf '%s\n' '(0000000001.000000)  can0 001#FFFFFFFFFFFFFFFC T' \
          '(0000000001.000100) vcan0 000#01FFFF7FFFFF2801 R' '(1.000200) can0 001#R8 T' \
          '(000.500000) can0 00000123#R R' '(2.000000) can0 20000080#' |
      $tool --driver mit)
[ "$(echo "$out" | wc -l)" -eq 5 ] || fail "five frames, five lines: $out"
echo "$out" | sed -n 1p | grep -qF '"iface": "can0", "can_id": 1, "kind": "enter", "dir": "tx"}' ||
    fail "padded interface, direction: $(echo "$out" | sed -n 1p)"
echo "$out" | sed -n 2p | grep -qF '"kind": "reply", "dir": "rx", "id": 1, "p_rad": 12.5' ||
    fail "reply received: $(echo "$out" | sed -n 2p)"
echo "$out" | sed -n 3p | grep -qF '"can_id": 1, "kind": "remote", "dir": "tx", "dlc": 8}' ||
    fail "remote frame on the command ID: $(echo "$out" | sed -n 3p)"
echo "$out" | sed -n 4p | grep -qF '{"t_s": 0.5, "iface": "can0", "can_id": 291, "kind": "remote", "dir": "rx", "dlc": 0}' ||
    fail "python-can remote frame: $(echo "$out" | sed -n 4p)"
echo "$out" | sed -n 5p | grep -qF '"can_id": 128, "kind": "error_frame", "data": ""}' ||
    fail "python-can error frame: $(echo "$out" | sed -n 5p)"
out=$(printf '(1.000000) can0 705#R\n' | $tool --driver cia402 --node 5)
echo "$out" | grep -qF '"can_id": 1797, "kind": "remote", "dlc": 0}' || fail "cia402 remote: $out"

# a refused line says why
set +e
printf '(1.000000) can0 001#00 X\n(000000001.000000) can0 001#00\n(1.000000) can0 001#R0\n' |
    $tool --driver mit >/dev/null 2>"$err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "refused lines: exit $rc"
grep -qF '<stdin>:1: error: not a candump line: after the frame only " R" or " T"' "$err" ||
    fail "bad suffix: $(cat "$err")"
grep -qF '<stdin>:2: error: not a candump line: the seconds are zero-padded' "$err" ||
    fail "9-digit padding: $(cat "$err")"
grep -qF '<stdin>:3: error: not a candump line: a remote frame is written R or R1..R8' "$err" ||
    fail "R0: $(cat "$err")"
set +e
printf '(1.000000) can0 001#00\nnot a line\n' | $tool --driver mit >/dev/null 2>"$err"
rc=$?
set -e
[ $rc -eq 1 ] || fail "malformed line: exit $rc"
grep -q '<stdin>:2: error' "$err" || fail "malformed line position"
# ---- hostile logs ----------------------------------------------------------
# A comment or a junk prefix of any length never lets a frame out of its
# line, whatever the reader's buffer size: 600 lines, every prefix length.
log="$tmp/long.log"
pad=$(head -c 300 /dev/zero | tr '\0' x)
for n in $(seq 1 300); do
    printf '#%s(1.000000) can0 001#00\ny%s(1.000000) can0 001#00\n' "${pad:0:n}" "${pad:0:n}"
done >"$log"
set +e
out=$($tool --driver mit "$log" 2>"$err")
rc=$?
set -e
[ -z "$out" ] || fail "a frame decoded from the tail of a long line: $(echo "$out" | head -n 2)"
[ $rc -eq 1 ] || fail "long junk lines: exit $rc"
[ "$(grep -c 'error' "$err")" -eq 300 ] || fail "300 junk lines, $(grep -c error "$err") errors"
grep -q "^$log:600: error: " "$err" || fail "line numbers after long lines: $(tail -n 1 "$err")"
grep -q "^$log:601:" "$err" && fail "line numbers run past the file"

# a long line is one error with its own number; the next line keeps its number
{ head -c 5000 /dev/zero | tr '\0' z; printf '\n(1.000000) can0 001#0\n'; } >"$log"
set +e
$tool --driver mit "$log" >/dev/null 2>"$err"
set -e
grep -q "^$log:1: error: line longer than" "$err" || fail "long line: $(head -n 1 "$err")"
grep -q "^$log:2: error: not a candump line" "$err" || fail "line after a long line: $(cat "$err")"
[ "$(wc -l <"$err")" -eq 2 ] || fail "two bad lines, $(wc -l <"$err") messages"

# a NUL byte ends nothing: the line is refused, not cut short
set +e
printf '(1.000000) can0 001#00\0 trailing\n' | $tool --driver mit >"$tmp/out" 2>"$err"
rc=$?
set -e
[ $rc -eq 1 ] && [ ! -s "$tmp/out" ] || fail "NUL inside a line: exit $rc, $(cat "$tmp/out")"

# time stamps: exact to the microsecond as JSON numbers, or refused with FILE:LINE
out=$(printf '(1700000000.123456) can0 001#00\n(4294967295.999999) can0 001#00\n(9.950000) can0 001#00\n' |
      $tool --driver mit)
for t in 1700000000.123456 4294967295.999999 9.95; do
    echo "$out" | grep -qF "{\"t_s\": $t, " || fail "t_s $t printed as: $out"
done
for t in 4294967296.000000 18446744073709.551615 18446744073709.999999 99999999999999.000000; do
    set +e
    out=$(printf '(1.000000) can0 001#00\n(%s) can0 001#00\n' "$t" | $tool --driver mit 2>"$err")
    rc=$?
    set -e
    [ $rc -eq 1 ] || fail "time stamp $t: exit $rc, printed $out"
    [ "$(echo "$out" | wc -l)" -eq 1 ] || fail "time stamp $t printed: $out"
    grep -q '^<stdin>:2: error: ' "$err" || fail "time stamp $t: $(cat "$err")"
done

# the interface name is a JSON string whatever it holds
out=$(printf '(1.000000) a"b\\c{ 001#00\n' | $tool --driver cia402)
echo "$out" | grep -qF '"iface": "a\"b\\c{"' || fail "interface name not escaped: $out"

# a result that cannot be written is an error
set +e
printf '(1.000000) can0 001#00\n' | $tool --driver mit >/dev/full 2>"$err"
rc=$?
set -e
[ $rc -ne 0 ] || fail "writing to a full device: exit 0"
grep -q 'standard output' "$err" || fail "no message for a failed write: $(cat "$err")"
set +e
$tool --driver can-fd </dev/null >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad --driver"
set -e
echo "test_candecode: ok"
