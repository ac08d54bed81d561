#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Processor in the loop: the firmware runs on the emulated STM32F405 (the
# PIL image in QEMU's netduinoplus2, -icount shift=0, in lockstep with the
# SIL over USART1) and keeps the walker walking; a silent drive reaches the
# safe state within the bound of the host build on the same run.
#   the same run twice, host firmware and PIL: POW, PIL_SECONDS (30) s, the
#   drive silent from PIL_SECONDS - 1 s
#   PIL: every tick answered (PIL_SECONDS x 1000), 0 late ticks (an
#   instruction count per tick beyond 168,000: the period at 168 MHz, CPI 1),
#   no link errors; not fallen; walking speed within 5 % of the host's;
#   the same latched faults; time to the safe state <= the host's
# The link's bytes into the image pass QEMU's USART one at a time: 5..9 ms
# of wall time per tick on this 2-core machine, loaded (the instructions of
# a tick are not what limits it). PIL_SECONDS=8 for a quicker look.
set -euo pipefail
cd "$(dirname "$0")/../../.."
secs=${PIL_SECONDS:-30}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
make --no-print-directory stm32f4 build/ankle-sil >"$tmp/build.log" 2>&1 ||
    { cat "$tmp/build.log"; exit 1; }
# what --pil refuses: a fault inside the firmware, a missing image, another driver
expect_refusal() { # WHAT ARGS...: exit status 1 and a message matching WHAT
    local what=$1 rc=0
    shift
    build/ankle-sil --duration 1 "$@" >/dev/null 2>"$tmp/err" || rc=$?
    [ $rc -eq 1 ] && grep -q "$what" "$tmp/err" || { cat "$tmp/err"; echo "FAIL: $*" >&2; exit 1; }
}
expect_refusal "fault profile-corrupt reaches into the firmware" \
    --pil build/stm32f4/ankle-stm32-pil.elf --fault profile-corrupt@0.5
expect_refusal "cannot read the image" --pil "$tmp/none.elf"
expect_refusal "runs the MIT drive at 1000 Hz" --pil build/stm32f4/ankle-stm32-pil.elf --driver cia402
fault_t=$(awk -v s="$secs" 'BEGIN { print s - 1 }')
args=(--profile profiles/pow.yaml --duration "$secs" --fault "driver-silent@$fault_t" --json)
# exit 3: the silent drive's fault latched (0 would mean it did not)
rc=0; build/ankle-sil "${args[@]}" >"$tmp/host.json" || rc=$?
[ $rc -eq 3 ] || { echo "FAIL: the host run exited $rc, not 3" >&2; exit 1; }
rc=0; timeout 600 build/ankle-sil "${args[@]}" --pil build/stm32f4/ankle-stm32-pil.elf >"$tmp/pil.json" || rc=$?
[ $rc -eq 3 ] || { echo "FAIL: the PIL run exited $rc, not 3" >&2; exit 1; }
python3 - "$tmp/host.json" "$tmp/pil.json" "$secs" <<'PY'
import json
import sys

host, pil, secs = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), float(sys.argv[3])
p = pil["pil"]
def check(ok, what):
    if not ok:
        sys.exit("FAIL: " + what)
check(p["ticks"] == round(secs * 1000), "ticks %d, expected %d" % (p["ticks"], secs * 1000))
check(pil["deadline_misses"] == 0, "late ticks: %d" % pil["deadline_misses"])
check(p["link_errors"] == 0, "link errors: %d" % p["link_errors"])
check(p["tick_instructions_max"] < 168000, "a tick of %d instructions" % p["tick_instructions_max"])
check(not pil["fell"], "the walker fell at %s s" % pil["t_fell_s"])
check(pil["strides"] >= 3, "%d strides measured" % pil["strides"])
hv, pv = host["walking_speed_m_s"], pil["walking_speed_m_s"]
check(abs(pv - hv) <= 0.05 * hv, "speed %.4f m/s, host %.4f m/s" % (pv, hv))
check(pil["faults"] == host["faults"], "faults %s, host %s" % (pil["faults"], host["faults"]))
ht, pt = host["time_to_safe_ms"][0], pil["time_to_safe_ms"][0]
check(pt["applied"] and not pt["already_safe"] and pt["ms"] is not None, "fault not judged: %s" % pt)
check(pt["ms"] <= ht["ms"], "safe after %.1f ms, host %.1f ms" % (pt["ms"], ht["ms"]))
print("test_pil: %d ticks, tick mean %.0f / max %.0f instructions, speed %.4f m/s (host %.4f), "
      "stride %.3f s (host %.3f), safe after %.1f ms (host %.1f), wall %.1f s"
      % (p["ticks"], p["tick_instructions_mean"], p["tick_instructions_max"], pv, hv,
         pil["stride_time_s"], host["stride_time_s"], pt["ms"], ht["ms"], pil["wall_s"]))
PY
