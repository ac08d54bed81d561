#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-fw's loop timing against the drive emulator process over a local
# datagram link, for BENCH_FW_SECONDS (default 60). This machine is shared
# and not real-time: the histogram is what it is here, not a hardware figure.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${BENCH_FW_SECONDS:-60}
sock=$(mktemp -u /tmp/ankle-bench-XXXXXX)
build/ankle-mitemu --can "unix:$sock" --duration $((secs + 5)) >/dev/null &
emu=$!
trap 'kill $emu 2>/dev/null || true' EXIT
sleep 0.2
out=$(build/ankle-fw --can "unix:$sock" --profile profiles/pow.yaml --activate --duration "$secs" 2>"$sock.err" || true)
grep -i warning "$sock.err" | sed "s/^/bench_fw_loop: /" || echo "bench_fw_loop: SCHED_FIFO and mlockall granted"
grep -- "-> FAULT" "$sock.err" | head -n 1 | sed "s/^ankle-fw: /bench_fw_loop: first fault: /" || true
rm -f "$sock.err"
echo "$out" | sed 's/^ankle-fw: /bench_fw_loop: /'
echo "bench_fw_loop: command: build/ankle-fw --can unix:SOCK --profile profiles/pow.yaml --activate --duration $secs (against build/ankle-mitemu)"
