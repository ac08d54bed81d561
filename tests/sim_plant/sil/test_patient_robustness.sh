#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The simulated patient as an oracle for tuning (issue 13, item 5): every
# powered condition's shipped walker set walks 30 s with its profile's
# push-off (sim_plant/analysis/push_off.h) scaled by 0.8, 0.9, 1.1 and 1.2,
# without a refit; so do the H0918 sets. The sets that walk 30 s with
# sensor noise of level 1 (two streams: seeds 101 and 202) and from a start
# at the ends of the speed band (1.1 and 1.5 m/s) go on doing so: the table
# below is what holds today (sim_plant/walker/params/README.md has the
# whole matrix; the others fall, and refits that walked were worse
# patients). And ankle-sil's --push-off-scale, --init-speed and
# --sensor-noise do what they say.
set -euo pipefail
cd "$(dirname "$0")/../../.."
sil=build/ankle-sil
fail() { echo "FAIL: $*"; exit 1; }
field() { sed -n "s/.*\"$1\": \\([^,}]*\\).*/\\1/p"; }
fell=()
for c in pow mc ijl rjl irjl dynbal; do
    for f in 0.8 0.9 1.1 1.2; do
        out=$($sil --plant walker --profile "profiles/$c.yaml" --duration 30 --push-off-scale "$f" --json || true)
        [ "$(field push_off_scale <<<"$out")" = "$f" ] || fail "$c x$f: the JSON does not echo the scale"
        [ "$(field outcome <<<"$out")" = '"walked"' ] ||
            fell+=("$c x$f: $(field outcome <<<"$out") at $(field t_fell_s <<<"$out") s")
    done
done
# the H0918 sets (model: H0918, BFSH and RF on both legs): PASS walks 30 s,
# POW 30 s at every push-off scale
for f in 0.8 0.9 1 1.1 1.2; do
    out=$($sil --plant walker --profile profiles/pow.yaml --walker-params sim_plant/walker/params/walker_pow_h0918.yaml \
        --duration 30 --push-off-scale "$f" --json || true)
    [ "$(field outcome <<<"$out")" = '"walked"' ] || fell+=("POW H0918 x$f: $(field outcome <<<"$out") at $(field t_fell_s <<<"$out") s")
done
out=$($sil --plant walker --profile profiles/pass.yaml --walker-params sim_plant/walker/params/walker_pass_h0918.yaml --duration 30 --json || true)
[ "$(field outcome <<<"$out")" = '"walked"' ] || fell+=("PASS H0918: $(field outcome <<<"$out") at $(field t_fell_s <<<"$out") s")
perturbed=(
    "--sensor-noise 1 --seed 101: pow mc ijl irjl dynbal"
    "--sensor-noise 1 --seed 202: pow mc ijl irjl dynbal"
    "--init-speed 1.1: pass pow mc dynbal"
    "--init-speed 1.5: pow mc"
)
for row in "${perturbed[@]}"; do
    case=${row%%:*}
    for c in ${row#*:}; do
        # shellcheck disable=SC2086 # the case is its words
        out=$($sil --plant walker --profile "profiles/$c.yaml" --duration 30 $case --json || true)
        [ "$(field outcome <<<"$out")" = '"walked"' ] ||
            fell+=("$c $case: $(field outcome <<<"$out") at $(field t_fell_s <<<"$out") s")
    done
done
[ ${#fell[@]} -eq 0 ] || fail "$(printf '%s; ' "${fell[@]}")"

# the options reach the walker: echoed, and they change the walk; no noise
# is no noise whatever the seed
walk() { $sil --plant walker --profile profiles/pow.yaml --duration 8 --json "$@" || true; } # a fall exits 4
exact=$(walk) noisy=$(walk --sensor-noise 1) fast=$(walk --init-speed 1.5)
[ "$(field sensor_noise <<<"$noisy")" = 1.0 ] && [ "$(field sensor_noise <<<"$exact")" = 0.0 ] || fail "sensor_noise not echoed"
[ "$(field init_speed_m_s <<<"$fast")" = 1.5 ] && [ "$(field init_speed_m_s <<<"$exact")" = 1.0 ] || fail "init_speed_m_s not echoed"
[ "$(field metabolic_cost_j_per_kg_m <<<"$noisy")" != "$(field metabolic_cost_j_per_kg_m <<<"$exact")" ] || fail "the noise changes nothing"
[ "$(field metabolic_cost_j_per_kg_m <<<"$fast")" != "$(field metabolic_cost_j_per_kg_m <<<"$exact")" ] || fail "the start speed changes nothing"
[ "$(walk --seed 5 | field metabolic_cost_j_per_kg_m)" = "$(field metabolic_cost_j_per_kg_m <<<"$exact")" ] ||
    fail "without noise the seed changes the walker"
[ "$(walk --sensor-noise 1 --seed 5 | field metabolic_cost_j_per_kg_m)" != "$(field metabolic_cost_j_per_kg_m <<<"$noisy")" ] ||
    fail "the noise does not follow the seed"
for bad in "--sensor-noise -1" "--sensor-noise 11" "--sensor-noise nan" "--init-speed 0.4" "--init-speed 2.1" "--init-speed x"; do
    # shellcheck disable=SC2086
    if $sil --plant walker --duration 1 $bad >/dev/null 2>/tmp/po_err.$$; then fail "$bad accepted"; fi
    grep -q "needs" /tmp/po_err.$$ || fail "$bad: $(cat /tmp/po_err.$$)"
done

# the scale reaches the torque: POW's profile peak grows with it
peak() { $sil --plant walker --profile profiles/pow.yaml --duration 5 --push-off-scale "$1" --json | field profile_peak_nm; }
lo=$(peak 0.8) mid=$(peak 1) hi=$(peak 1.2)
awk -v a="$lo" -v b="$mid" -v c="$hi" 'BEGIN { exit !(a < b && b < c) }' ||
    fail "profile peak does not follow the scale: $lo, $mid, $hi"

# refusals: out of range, and a passive foot (no push-off pattern)
for bad in 0.4 1.6 nan x; do
    if $sil --profile profiles/pow.yaml --push-off-scale "$bad" 2>/tmp/po_err.$$ >/dev/null; then fail "--push-off-scale $bad accepted"; fi
    grep -q "push-off-scale needs a factor in \[0.5, 1.5\]" /tmp/po_err.$$ || fail "--push-off-scale $bad: $(cat /tmp/po_err.$$)"
done
if $sil --plant walker --profile profiles/pass.yaml --push-off-scale 1.1 --duration 1 2>/tmp/po_err.$$ >/dev/null; then
    fail "a passive profile's push-off scaled"
fi
grep -q "the profile has no push-off pattern" /tmp/po_err.$$ || fail "passive: $(cat /tmp/po_err.$$)"
# a profile the device takes, but not with its push-off scaled up: refused, with why
hot=$(mktemp -d)
sed -e 's/peak: 0.4871}/peak: 1.8}/' -e '/^# crc32/d' profiles/pow.yaml >"$hot/hot.yaml"
build/ankle-profile sign "$hot/hot.yaml" >/dev/null
$sil --plant walker --profile "$hot/hot.yaml" --duration 1 >/dev/null 2>&1 || fail "the hot profile does not run unscaled"
if $sil --plant walker --profile "$hot/hot.yaml" --push-off-scale 1.2 --duration 1 2>/tmp/po_err.$$ >/dev/null; then
    fail "a push-off scaled past the profile's limit ran"
fi
grep -q "the profile with its push-off scaled by 1.2: pattern peak above the profile's torque limit" /tmp/po_err.$$ ||
    fail "scaled past the limit: $(cat /tmp/po_err.$$)"
# the bench's hip robot has no senses to perturb and walks at its own speed: refused, with why
for opt in "--sensor-noise 1" "--init-speed 1.2"; do
    # shellcheck disable=SC2086
    if $sil --plant bench --duration 1 $opt >/dev/null 2>/tmp/po_err.$$; then fail "bench $opt accepted"; fi
    grep -q "are the walker's: use --plant walker" /tmp/po_err.$$ || fail "bench $opt: $(cat /tmp/po_err.$$)"
done
rm -rf "$hot" /tmp/po_err.$$
echo "test_patient_robustness: ok"
