#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Instructions per ctl_step on Cortex-M4F code: the step loop is built as
# the STM32 image builds control/ (arm-none-eabi-gcc -mcpu=cortex-m4
# -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2, newlib; `make cross` proves the
# same sources freestanding) and run under qemu-arm, one instruction per translation block, counting
# executed instructions for 3000 and 3200 steps (all of the last 200
# walking); the difference / 200 is the instructions of one step. qemu-arm
# user mode refuses -cpu cortex-m4 on this host, so the same binary runs on
# -cpu cortex-a15, which executes the same Thumb-2 and VFPv4 instructions.
# Cycles are an estimate: instructions x CPI, for CPI 1.5 and 2.0.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=build/m4
mkdir -p $out
flags=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -std=c11 -I.
       -nostartfiles)
count() {
    arm-none-eabi-gcc "${flags[@]}" -DSTEPS="$1" tests/bench/m4/start.c tests/bench/m4/step_loop.c \
        control/*.c firmware/device.c -o "$out/steps_$1" -lm -lc
    qemu-arm -cpu cortex-a15 -singlestep -d nochain,exec -D /dev/stdout "$out/steps_$1" 2>/dev/null |
        grep -c '^Trace' || true
}
a=$(count 3000)
b=$(count 3200)
per=$(( (b - a) / 200 ))
awk -v n="$per" 'BEGIN {
    printf "bench_m4: ctl_step %d instructions (Cortex-M4F code, walking, 11 overlapping patterns; target < 1500)\n", n
    for (i = 0; i < 3; i++) {
        mhz = (i == 0) ? 168 : (i == 1) ? 120 : 80
        lo = n * 1.5 / mhz; hi = n * 2.0 / mhz
        printf "bench_m4:   at %d MHz, CPI 1.5..2.0: %.1f..%.1f us, %.1f..%.1f %% of a 1 ms period free\n",
               mhz, lo, hi, 100 - hi / 10, 100 - lo / 10
    }
}'
echo "bench_m4: command: make bench (tests/bench/bench_m4.sh)"
# an instruction count is exact under qemu-arm, so the target is a hard limit
[ "$per" -lt 1500 ] || { echo "bench_m4: FAIL: ctl_step $per instructions, target < 1500" >&2; exit 1; }
