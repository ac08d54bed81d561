#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Wake-up latency of this machine at 1 kHz, side by side and interleaved,
# BENCH_LATENCY_SECONDS (default 30) per run, medians of BENCH_LATENCY_RUNS
# (default 3):
#   cyclictest -m -p 80 -i 1000 -a 0   (rt-tests: the reference users know)
#   ankle-fw latency --cpu 0           (the same measurement with the firmware's clock code)
#   ankle-fw run --cpu 0               (the firmware's own wake histogram, 1 kHz against
#                                       ankle-mitemu --realtime pinned to the other core;
#                                       --cpu 0: the tick alone on CPU 0 as cyclictest's
#                                       thread is, the firmware's other threads on CPU 1)
# and, as the external view of that run, the drive emulator's own timing of
# the commands' arrival (--arrival-grid-us 1000). Target: the firmware's p99.9
# within 2x of cyclictest's in the same run. This machine is shared and not
# PREEMPT_RT: the figures are this machine's, not a board's.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${BENCH_LATENCY_SECONDS:-30}
runs=${BENCH_LATENCY_RUNS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

quantile_of_hist() { # FILE Q: "us count" lines (cyclictest's have leading zeros)
    awk -v q="$2" '!/^#/ { u[NR] = $1 + 0; c[NR] = $2 + 0; n += $2 }
        END { want = q * n; if (want > int(want)) want = int(want) + 1
              for (i = 1; i <= NR; i++) if (i in c) { acc += c[i]; if (acc >= want && want > 0) { print u[i]; exit } } }' "$1"
}
field() { sed -n "s/.*$2 \([0-9.]*\) us.*/\1/p" "$1" | head -n 1; }
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

for r in $(seq 1 "$runs"); do
    cyclictest -m -p 80 -i 1000 -a 0 -D "$secs" -q -h 20000 >"$tmp/ct.$r" 2>&1
    grep -v '^#' "$tmp/ct.$r" | awk '$2 + 0 > 0' >"$tmp/ct.$r.hist"
    quantile_of_hist "$tmp/ct.$r.hist" 0.99 >>"$tmp/ct.p99"
    quantile_of_hist "$tmp/ct.$r.hist" 0.999 >>"$tmp/ct.p999"
    sed -n 's/^# Max Latencies: 0*\([0-9]\)/\1/p' "$tmp/ct.$r" >>"$tmp/ct.max"

    build/ankle-fw latency --cpu 0 --duration "$secs" >"$tmp/lat.$r" 2>&1 || true
    field "$tmp/lat.$r" "p99" >>"$tmp/lat.p99"
    field "$tmp/lat.$r" "p99.9" >>"$tmp/lat.p999"
    field "$tmp/lat.$r" "max" >>"$tmp/lat.max"

    sock="$tmp/bus.$r"
    taskset -c 1 build/ankle-mitemu --can "unix:$sock" --realtime --arrival-grid-us 1000 \
        --duration $((secs + 3)) >"$tmp/emu.$r" 2>&1 &
    emu=$!
    sleep 0.3
    build/ankle-fw --cpu 0 --can "unix:$sock" --profile profiles/pow.yaml --activate \
        --duration "$secs" >"$tmp/run.$r" 2>"$tmp/run.$r.err" || true
    wait $emu || true
    grep "wake latency" "$tmp/run.$r" >"$tmp/run.$r.wake"
    field "$tmp/run.$r.wake" "p99" >>"$tmp/run.p99"
    field "$tmp/run.$r.wake" "p99.9" >>"$tmp/run.p999"
    field "$tmp/run.$r.wake" "max" >>"$tmp/run.max"
    grep "cycle time" "$tmp/run.$r" >"$tmp/run.$r.cycle"
    field "$tmp/run.$r.cycle" "p99" >>"$tmp/cyc.p99"
    sed -n 's/.*p50 \([0-9]*\) us, p99 \([0-9]*\) us.*/\2 \1/p' "$tmp/emu.$r" |
        awk '{ print $1 - $2 }' >>"$tmp/ext.spread"
    sed -n 's/.*cycle time (deadline to command sent) p50 \([0-9]*\) us, p99 \([0-9]*\) us.*/\2 \1/p' \
        "$tmp/run.$r" | awk '{ print $1 - $2 }' >>"$tmp/cyc.spread"
    grep -h "deadline misses\|faults seen" "$tmp/run.$r" | sed "s/^/bench_latency: run $r: /"
done

for k in ct lat run; do
    for q in p99 p999 max; do eval "${k}_$q=$(median <"$tmp/$k.$q")"; done
done
ext_spread=$(median <"$tmp/ext.spread")
cyc_spread=$(median <"$tmp/cyc.spread")
echo "bench_latency: $runs interleaved runs of $secs s at 1 kHz, medians (us):"
printf 'bench_latency:   %-44s p99 %5s  p99.9 %5s  max %6s\n' \
    "cyclictest -m -p 80 -i 1000 -a 0" "$ct_p99" "$ct_p999" "$ct_max" \
    "ankle-fw latency" "$lat_p99" "$lat_p999" "$lat_max" \
    "ankle-fw run (wake, against the emulator)" "$run_p99" "$run_p999" "$run_max"
echo "bench_latency: the run seen from outside: the emulator's arrival times spread p99 - p50 $ext_spread us; the firmware's own cycle time p99 - p50 $cyc_spread us"
ratio=$(awk -v a="$run_p999" -v b="$ct_p999" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
ratio_lat=$(awk -v a="$lat_p999" -v b="$ct_p999" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
verdict=$(awk -v r="$ratio" 'BEGIN { print (r <= 2.0 ? "met" : "NOT met") }')
echo "bench_latency: p99.9 ratio ankle-fw run / cyclictest $ratio (target <= 2: $verdict), ankle-fw latency / cyclictest $ratio_lat"
