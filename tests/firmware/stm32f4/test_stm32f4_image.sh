#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The STM32F405 images: `make stm32f4` builds them with -Werror and checks
# flash, RAM and stack (and the check fails an image that does not fit or
# links an allocator); the PIL image boots in QEMU's netduinoplus2, reads
# the profile from flash (packed by ankle-profile pack) and refuses a
# corrupt or missing one without ever commanding the drive; SysTick counts
# 168 per 1000 instructions under -icount shift=0; a fault (the CRASH
# message: an undefined instruction) sends the damping command, then resets.
set -euo pipefail
cd "$(dirname "$0")/../../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
link() { timeout 60 python3 tests/firmware/stm32f4/pil_link.py "$@"; }

make --no-print-directory stm32f4 build/ankle-profile >"$tmp/build.log" 2>&1 ||
    { cat "$tmp/build.log"; fail "make stm32f4"; }
for img in ankle-stm32 ankle-stm32-pil; do
    tools/mcu-size.sh "build/stm32f4/$img.elf" | tee "$tmp/size.log"
    grep -qE "^$img.elf: flash [0-9]+ bytes .* worst stack [0-9]+ bytes" "$tmp/size.log" ||
        fail "$img: no size line"
done
image=build/stm32f4/ankle-stm32-pil.elf

# the size check itself: an image with too much RAM, and one that links malloc
cat >"$tmp/big.c" <<'C'
#include <stdlib.h>
void *_sbrk(int n);
void *_sbrk(int n) { (void)n; return (void *)-1; }
static volatile char big[BIG];
void reset_handler(void);
void reset_handler(void) { big[0] = (char)(long)malloc(4); for (;;) ; }
C
mcu_cc() { arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -nostartfiles \
    --specs=nano.specs -T firmware/stm32f4/stm32f405.ld -Wl,--no-warn-rwx-segments "$@"; }
if mcu_cc -DBIG=125000 "$tmp/big.c" -o "$tmp/big.elf" 2>"$tmp/big.err"; then
    fail "an image with 125000 bytes of .bss linked"
fi
grep -q "STACK_MIN" "$tmp/big.err" || { cat "$tmp/big.err"; fail "no stack-room message"; }
mcu_cc -DBIG=16 "$tmp/big.c" -o "$tmp/malloc.elf"
if tools/mcu-size.sh "$tmp/malloc.elf" >"$tmp/size.out" 2>&1; then
    fail "mcu-size.sh passed an image that links malloc"
fi
grep -q "an allocator is linked" "$tmp/size.out" || { cat "$tmp/size.out"; fail "no allocator message"; }

# a good profile: boot, the calibration, ready; two ticks (START at tick 2)
build/ankle-profile pack profiles/pow.yaml -o "$tmp/pow.bin" | grep -q 'packed "POW"'
[ "$(stat -c %s "$tmp/pow.bin")" -eq 584 ] || fail "packed profile is not 584 bytes"
link "$image" "$tmp/pow.bin" --ticks 3 --wait 10 >"$tmp/good.out"
grep -qx "TEXT profile POW" "$tmp/good.out" || { cat "$tmp/good.out"; fail "profile not read"; }
# 20000 instructions (and the few that read the counter) at 1 ns each on a
# 168 MHz counter: 3360 counts, +-1 for where the first count edge falls
counts=$(sed -n 's/^TEXT calibration: 20000 instructions, \([0-9]*\) counts$/\1/p' "$tmp/good.out")
[ -n "$counts" ] && [ "$counts" -ge 3359 ] && [ "$counts" -le 3362 ] ||
    { cat "$tmp/good.out"; fail "SysTick is not 0.168 counts per instruction"; }
grep -qx "TEXT ankle-stm32-pil: ready" "$tmp/good.out" || fail "not ready"
grep -qE "^DONE 1 [0-9]+ 1$" "$tmp/good.out" || { cat "$tmp/good.out"; fail "tick 1 not IDLE"; }
grep -qE "^DONE 2 [0-9]+ 2$" "$tmp/good.out" || { cat "$tmp/good.out"; fail "tick 2 not CALIBRATE"; }
grep -qx "FRAME 001 fffffffffffffffc" "$tmp/good.out" || fail "no MIT enter command after START"

# a corrupt profile (one byte of the name) and none at all: refused, never commanded
cp "$tmp/pow.bin" "$tmp/bad.bin"
printf 'X' | dd of="$tmp/bad.bin" bs=1 seek=9 conv=notrunc status=none
link "$image" "$tmp/bad.bin" --wait 4 >"$tmp/bad.out" || true
grep -qx "TEXT profile refused: CRC mismatch (corrupt)" "$tmp/bad.out" ||
    { cat "$tmp/bad.out"; fail "a corrupt profile was not refused"; }
grep -q "not started: the drive is never commanded" "$tmp/bad.out" || fail "no refusal line"
! grep -q "^FRAME\|ready" "$tmp/bad.out" || fail "the image went on with a corrupt profile"
link "$image" - --wait 4 >"$tmp/none.out" || true
grep -qx "TEXT profile refused: not a profile (bad magic)" "$tmp/none.out" ||
    { cat "$tmp/none.out"; fail "an empty flash sector was not refused"; }

# the fault path: after 30 ticks a UsageFault; the damping command (MIT:
# position and velocity at mid-range, kp 0, kd = kd_safe / ratio^2 =
# 4 / 64 N*m*s/rad at the drive, torque 0), the cause, a reset (-no-reboot: exit)
link "$image" "$tmp/pow.bin" --ticks 30 --crash --wait 10 >"$tmp/crash.out"
frame=$(grep "^FRAME 001 " "$tmp/crash.out" | tail -n 1 | cut -d' ' -f3)
[ "$(sed -n '$p' "$tmp/crash.out")" = "EXIT 0" ] || { cat "$tmp/crash.out"; fail "no reset"; }
grep -qx "TEXT fault 4: damping sent, reset" "$tmp/crash.out" || fail "no fault line"
python3 - "$frame" <<'PY'
import sys
d = bytes.fromhex(sys.argv[1])
p = d[0] << 8 | d[1]
v = d[2] << 4 | d[3] >> 4
kp = (d[3] & 0xF) << 8 | d[4]
kd = d[5] << 4 | d[6] >> 4
t = (d[6] & 0xF) << 8 | d[7]
kd_drive = kd * 5.0 / 4095  # AK80-9: kd 0..5
assert p in (32767, 32768) and v in (2047, 2048) and t in (2047, 2048), (p, v, t)
assert kp == 0, kp
assert abs(kd_drive - 4.0 / 64) < 5.0 / 4095, kd_drive
print("damping frame: kd %.4f N*m*s/rad at the drive, kp 0, torque 0" % kd_drive)
PY
# the board image in QEMU: profile and configuration accepted; QEMU has no
# bxCAN (its registers read 0), so the bounded wait for the initialisation
# acknowledge ends and the image refuses to start
timeout 4 qemu-system-arm -M netduinoplus2 -display none -monitor none -serial "file:$tmp/board.out" \
    -kernel build/stm32f4/ankle-stm32.elf -device "loader,file=$tmp/pow.bin,addr=0x080E0000" \
    -icount shift=0 -no-reboot 2>/dev/null || true
tr -d '\r' <"$tmp/board.out" >"$tmp/board.txt"
for line in "ankle-stm32: boot" "profile POW" \
    "bxcan: I/O error (no initialisation acknowledge or no bit timing)" \
    "ankle-stm32: not started: the drive is never commanded"; do
    grep -qxF "$line" "$tmp/board.txt" || { cat "$tmp/board.txt"; fail "board image: no '$line'"; }
done
echo "test_stm32f4_image: ok"
