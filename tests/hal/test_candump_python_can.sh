#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Interoperability of the candump log format (hal/candump.h) with python-can
# (Debian's python3-can, 4.1.0 on bookworm; the helper is candump_python_can.py):
#  - python-can reads every frame of a 30 s SIL run's can.log, each one back
#    to the same `candump -L` line, and ankle-candecode decodes them all;
#  - python-can's own writer (CanutilsLogWriter) rewrites that log, with its
#    "%f" time stamps and " R" suffix, and ankle-candecode decodes it to the
#    same objects (plus "dir": "rx");
#  - a log python-can writes with data, remote, extended and error frames in
#    both directions decodes to exactly the expected objects.
# python3-can is a test dependency (tools/deps.sh test): without it this fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
# Debian's interpreter, where python3-can is installed (a python3 earlier
# in PATH, such as a pyenv shim, does not see Debian's dist-packages).
py=/usr/bin/python3
helper=tests/hal/candump_python_can.py
decode=build/ankle-candecode
"$py" -c 'import can' 2>/dev/null ||
    fail "python-can is missing: install python3-can (tools/deps.sh test)"
version=$("$py" -c 'import can; print(can.__version__)')

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# ---- our log, read by python-can ------------------------------------------
build/ankle-sil --duration 30 --out "$tmp/sil" >"$tmp/sil.out" 2>&1 || fail "ankle-sil: $(tail -n 3 "$tmp/sil.out")"
log=$tmp/sil/can.log
frames=$(wc -l <"$log")
[ "$frames" -gt 0 ] || fail "the SIL wrote no frames"
tail -n 1 "$log" | grep -q '^(0000000030\.000000) sim0 ' || fail "the log does not end at 30 s: $(tail -n 1 "$log")"
read_out=$("$py" "$helper" read "$log") || fail "python-can $version: $read_out"
[ "$read_out" = "frames $frames mismatches 0" ] ||
    fail "python-can $version read '$read_out' from $frames lines"
"$decode" --driver mit "$log" >"$tmp/ours.jsonl" 2>"$tmp/err" || fail "ankle-candecode: $(head -n 3 "$tmp/err")"
[ "$(wc -l <"$tmp/ours.jsonl")" -eq "$frames" ] || fail "ankle-candecode: $(wc -l <"$tmp/ours.jsonl") objects for $frames frames"

# ---- python-can's writer, read by ankle-candecode -----------------------------
"$py" "$helper" rewrite "$log" "$tmp/py.log" || fail "python-can could not rewrite the log"
[ "$(grep -c ' R$' "$tmp/py.log")" -eq "$frames" ] || fail "python-can did not write a direction on every line"
grep -q '^(0\.001000) sim0 ' "$tmp/py.log" || fail "python-can's time stamps are not \"%f\": $(head -n 1 "$tmp/py.log")"
"$decode" --driver mit "$tmp/py.log" >"$tmp/py.jsonl" 2>"$tmp/err" ||
    fail "ankle-candecode refused python-can's log: $(head -n 3 "$tmp/err")"
sed 's/"kind": "\([a-z_]*\)", "dir": "rx"/"kind": "\1"/' "$tmp/py.jsonl" >"$tmp/py-nodir.jsonl"
[ "$(grep -c '"dir": "rx"' "$tmp/py.jsonl")" -eq "$frames" ] || fail "not every frame says it was received"
cmp -s "$tmp/ours.jsonl" "$tmp/py-nodir.jsonl" ||
    fail "python-can's copy decodes differently: $(diff "$tmp/ours.jsonl" "$tmp/py-nodir.jsonl" | head -n 4)"

# ---- every kind of frame python-can writes ---------------------------------
"$py" "$helper" write "$tmp/kinds.log" || fail "python-can could not write"
"$decode" --driver mit "$tmp/kinds.log" >"$tmp/kinds.jsonl" 2>"$tmp/err" ||
    fail "ankle-candecode refused python-can's frames: $(cat "$tmp/err")"
cat >"$tmp/want.jsonl" <<'EOF'
{"t_s": 1700000000.123456, "iface": "can0", "can_id": 1, "kind": "enter", "dir": "tx"}
{"t_s": 1700000000.124, "iface": "can1", "can_id": 0, "kind": "reply", "dir": "rx", "id": 1, "p_rad": 12.5, "v_rad_s": -0.01221, "t_nm": 18.0, "temp_c": 40.0, "error": "over_temperature"}
{"t_s": 1700000000.124456, "iface": "can0", "can_id": 1, "kind": "remote", "dir": "rx", "dlc": 0}
{"t_s": 1700000000.125456, "iface": "can0", "can_id": 448585456, "kind": "other", "dir": "tx", "data": "DEAD"}
{"t_s": 1700000000.126456, "iface": "can0", "can_id": 291, "kind": "remote", "dir": "tx", "dlc": 0}
{"t_s": 1700000000.127456, "iface": "can0", "can_id": 128, "kind": "error_frame", "data": "0004000000000000"}
{"t_s": 1700000000.128456, "iface": "vcan0", "can_id": 2047, "kind": "other", "dir": "tx", "data": ""}
EOF
cmp -s "$tmp/want.jsonl" "$tmp/kinds.jsonl" ||
    fail "python-can's frames: $(diff "$tmp/want.jsonl" "$tmp/kinds.jsonl")"
echo "test_candump_python_can: ok (python-can $version: $frames SIL frames read; its writer's copy and 7 kinds of frame decoded)"
