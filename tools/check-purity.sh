#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Prove control/ is pure and freestanding: it compiles for Cortex-M4F with
# -ffreestanding -Werror, includes only freestanding headers and <math.h>,
# leaves no undefined symbol that newlib's libm does not define, and has no
# writable globals (.data/.bss).
# Usage: tools/check-purity.sh CONTROL_DIR OUT_DIR
set -euo pipefail
src=${1:?control dir}
out=${2:?output dir}
CC=${CROSS_CC:-arm-none-eabi-gcc}
FLAGS=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffreestanding
       -std=c11 -O2 -Wall -Wextra -Werror -Wdouble-promotion -Wshadow -fno-common)
allowed_headers='^(math|stdbool|stdint|stddef|float|limits)\.h$'

mkdir -p "$out"
fail=0
while IFS= read -r line; do
    hdr=$(sed -E 's/^[^<]*<([^>]+)>.*/\1/' <<<"${line#*:*:}")
    if ! grep -Eq "$allowed_headers" <<<"$hdr"; then
        echo "purity: ${line%%:*}: includes <$hdr>, which is not a freestanding header" >&2
        fail=1
    fi
done < <(grep -HnE '^\s*#\s*include\s*<' "$src"/*.c "$src"/*.h || true)

objs=()
for c in "$src"/*.c; do
    o="$out/$(basename "${c%.c}").o"
    "$CC" "${FLAGS[@]}" -I"$src" -c "$c" -o "$o"
    objs+=("$o")
done
arm-none-eabi-ld -r -o "$out/control.o" "${objs[@]}"

libm=$("$CC" "${FLAGS[@]}" -print-file-name=libm.a)
arm-none-eabi-nm --defined-only -g "$libm" 2>/dev/null | awk 'NF==3{print $3}' | sort -u >"$out/libm.syms"
arm-none-eabi-nm -u "$out/control.o" | awk '{print $2}' | sort -u >"$out/undefined.syms"
extra=$(comm -23 "$out/undefined.syms" "$out/libm.syms")
if [ -n "$extra" ]; then
    echo "purity: control/ needs symbols outside libm: $extra" >&2
    fail=1
fi
writable=$(arm-none-eabi-nm "$out/control.o" | awk '$2 ~ /^[DdBbCc]$/ {print $3}')
if [ -n "$writable" ]; then
    echo "purity: control/ has writable globals: $writable" >&2
    fail=1
fi
[ $fail -eq 0 ] || exit 1
echo "purity: ok; libm symbols used: $(tr '\n' ' ' <"$out/undefined.syms")"
arm-none-eabi-size "$out/control.o" | tail -n 1 | awk '{print "purity: control.o text " $1 " B, data " $2 " B, bss " $3 " B"}'
