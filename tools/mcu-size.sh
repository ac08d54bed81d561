#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Flash, RAM and worst-case stack of an STM32F405 image; fails when it does
# not fit or when an allocator is linked (the images have no heap).
# Usage: tools/mcu-size.sh IMAGE.elf
#   flash  .isr_vector + .text (code and constants) + .data's load image,
#          against the program's 896 KB (flash sectors 0..10; sector 11 is the profile's)
#   RAM    .data + .bss, against 128 KB of SRAM
#   stack  tools/mcu-stack.py: the deepest call path from reset, plus the
#          SysTick handler, plus the deepest fault handler (each exception
#          stacking an FPU frame), against what SRAM leaves above .bss
set -euo pipefail
elf=${1:?image}
flash_max=$((896 * 1024))
ram_max=$((128 * 1024))
read -r text data bss _ < <(arm-none-eabi-size "$elf" | tail -n 1)
flash=$((text + data))
ram=$((data + bss))
faults=hard_fault_handler,usage_fault_handler,bus_fault_handler,mem_manage_handler,nmi_handler,unexpected_handler
stack_out=$(python3 "$(dirname "$0")/mcu-stack.py" "$elf" reset_handler systick_isr "$faults")
stack=$(sed -n 's/^worst //p' <<<"$stack_out")
free=$((ram_max - ram))
name=$(basename "$elf")
printf '%s: flash %d bytes (%.1f %% of %d KB), RAM %d bytes static (%.1f %% of %d KB), worst stack %d bytes of the %d left\n' \
    "$name" "$flash" "$(awk -v a=$flash -v b=$flash_max 'BEGIN{print 100*a/b}')" $((flash_max / 1024)) \
    "$ram" "$(awk -v a=$ram -v b=$ram_max 'BEGIN{print 100*a/b}')" $((ram_max / 1024)) "$stack" "$free"
sed -n '2,$p' <<<"$stack_out" | sed "s/^/$name: stack /"
fail=0
[ "$flash" -le "$flash_max" ] || { echo "$name: flash over the program's $flash_max bytes" >&2; fail=1; }
[ $((ram + stack)) -le "$ram_max" ] || { echo "$name: RAM and stack over $ram_max bytes" >&2; fail=1; }
if arm-none-eabi-nm "$elf" | grep -qwE '_?malloc|_malloc_r|_sbrk|_sbrk_r'; then
    echo "$name: an allocator is linked (the images have no heap)" >&2
    fail=1
fi
exit $fail
