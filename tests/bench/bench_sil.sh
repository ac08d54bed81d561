#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# SIL real-time factor, bench plant, POW, 20 strides: five runs, the median.
set -euo pipefail
cd "$(dirname "$0")/../.."
cmd="build/ankle-sil --plant bench --profile profiles/pow.yaml --strides 20 --json"
rfs=()
for i in 1 2 3 4 5; do
    rfs+=("$($cmd | sed -n 's/.*"realtime_factor": \([0-9.]*\).*/\1/p')")
done
median=$(printf '%s\n' "${rfs[@]}" | sort -g | sed -n 3p)
echo "bench_sil: real-time factor median ${median}x (runs: ${rfs[*]}); command: $cmd"
