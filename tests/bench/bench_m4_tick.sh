#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole firmware tick (fw_tick: frames in, state machine, controller,
# command out) on the emulated Cortex-M4F: the PIL image in QEMU's
# netduinoplus2 under -icount shift=0, walking POW against the SIL's walker
# (ankle-sil --pil). SysTick times each tick on the 168 MHz core clock; at
# shift 0 an instruction is 1 ns of emulated time, so 1000 instructions are
# 168 counts (the image checks this at every boot). Prints the per-tick
# histogram in instructions and the budget at 168 MHz for CPI 1 and 2 (the
# M4's CPI with flash wait states and the ART accelerator is not modelled:
# an estimate until measured on a board). The PIL tick's command goes out
# over the USART link (CRC and byte writes), the board image's through
# bxCAN mailbox writes: the board's tick is somewhat cheaper.
# BENCH_PIL_SECONDS (default 10) simulated seconds.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${BENCH_PIL_SECONDS:-10}
make --no-print-directory stm32f4 build/ankle-sil >/dev/null
out=$(mktemp)
trap 'rm -f "$out"' EXIT
build/ankle-sil --profile profiles/pow.yaml --duration "$secs" --json \
    --pil build/stm32f4/ankle-stm32-pil.elf 2>/dev/null >"$out"
python3 - "$out" <<'PY'
import json
import sys

j = json.load(open(sys.argv[1]))
p = j["pil"]
w = p["histogram_bin_instructions"]
h = p["histogram"]
n = sum(h)
print("bench_m4_tick: fw_tick on the emulated STM32F405, %d ticks (POW, walker, %.0f s), "
      "state %s, fell %s" % (n, j["sim_s"], j["final_state"], j["fell"]))
print("bench_m4_tick:   instructions       ticks   share    at 168 MHz, CPI 1..2")
seen = 0
pct = {}
for b, c in enumerate(h):
    seen += c
    for q in (0.5, 0.99, 0.999):
        if q not in pct and seen >= q * n:
            pct[q] = (b + 1) * w
    if c == 0:
        continue
    lo, hi = b * w, (b + 1) * w
    label = "%6d..%-6d" % (lo, hi) if b < len(h) - 1 else "%6d..      " % lo
    print("bench_m4_tick:   %s  %8d  %5.1f %%   %5.1f..%5.1f us" % (label, c, 100.0 * c / n,
          lo / 168.0, 2 * hi / 168.0))
mx = p["tick_instructions_max"]
print("bench_m4_tick: mean %.0f, p50 <= %d, p99 <= %d, p99.9 <= %d, max %.0f instructions"
      % (p["tick_instructions_mean"], pct[0.5], pct[0.99], pct[0.999], mx))
print("bench_m4_tick: the longest is tick %d; every other tick <= %.0f instructions (target: "
      "every tick < 3000; fw_init seals the profile, a swap's tick would validate it in full)"
      % (p["tick_of_max"], p["tick_instructions_max_other"]))
print("bench_m4_tick: budget: 1 ms at 168 MHz = 168000 cycles; the longest tick is %.1f..%.1f us "
      "(CPI 1..2), %.1f..%.1f %% of the period" % (mx / 168, 2 * mx / 168, mx / 1680, 2 * mx / 1680))
print("bench_m4_tick: late ticks %d, link errors %d; command: make bench (tests/bench/bench_m4_tick.sh)"
      % (j["deadline_misses"], p["link_errors"]))
# instruction counts under -icount are exact: the target is a hard limit
if mx >= 3000:
    sys.exit("bench_m4_tick: FAIL: tick %d took %.0f instructions, target < 3000"
             % (p["tick_of_max"], mx))
PY
