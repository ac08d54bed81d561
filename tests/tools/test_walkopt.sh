#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-walkopt: the same seed gives the same parameters whatever the number
# of worker processes; a resumed run equals one that did not stop; progress
# is printed; feed-forward patterns move by their own steps; bad options are
# refused.
set -euo pipefail
cd "$(dirname "$0")/../.."
opt=build/ankle-walkopt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
common=(--init sim_plant/walker/params/walker.yaml --profile profiles/pow.yaml --duration 2 --pop 6 --seed 9)
fail() { echo "FAIL: $*"; exit 1; }

$opt "${common[@]}" --generations 3 --jobs 1 -o "$tmp/a.yaml" >"$tmp/a.log"
$opt "${common[@]}" --generations 3 --jobs 3 -o "$tmp/b.yaml" >"$tmp/b.log"
cmp -s <(grep -v '^#' "$tmp/a.yaml") <(grep -v '^#' "$tmp/b.yaml") || fail "jobs 1 and 3 differ"
grep -q 'gen    3/3  best' "$tmp/a.log" || fail "no progress line: $(cat "$tmp/a.log")"
grep -q 'left' "$tmp/a.log" || fail "no time-left estimate"

$opt "${common[@]}" --generations 1 --jobs 2 -o "$tmp/c.yaml" >/dev/null
$opt "${common[@]}" --generations 3 --jobs 2 -o "$tmp/c.yaml" --resume >/dev/null
cmp -s <(grep -v '^#' "$tmp/a.yaml") <(grep -v '^#' "$tmp/c.yaml") || fail "resumed run differs"
cmp -s "$tmp/a.yaml.cmaes" "$tmp/c.yaml.cmaes" || fail "resumed optimiser state differs"
# a resume refuses the state of another search, and leaves it as it was
cp "$tmp/c.yaml.cmaes" "$tmp/c.state"
refused() { # OPTIONS... -> exit 1 and the reason, the state untouched
    local st=0
    $opt "${common[@]}" --generations 4 -o "$tmp/c.yaml" --resume "$@" >/dev/null 2>"$tmp/err" || st=$?
    [ $st -eq 1 ] && grep -q "cannot resume from $tmp/c.yaml.cmaes: written for another search" "$tmp/err" &&
        cmp -s "$tmp/c.yaml.cmaes" "$tmp/c.state" || fail "resumed with $*: exit $st $(cat "$tmp/err")"
}
for other in "--seed 8" "--duration 3" "--speed 1.1:1.4" "--std-factor 0.06" "--kin-weight 0.123" \
    "--grf-weight 2" "--w-effort 1" "--w-knee-intact 1" "--w-knee-residual 1" "--w-wbam 1" \
    "--push-off-scales 0.9" "--init-speeds 1.1" "--push-off-scales 0.9,1.1" "--sensor-noise 1" "--split-legs" \
    "--init sim_plant/walker/params/walker_pow.yaml"; do
    # shellcheck disable=SC2086 # each is an option and its value
    refused $other
done
# an edited set (a number outside the searched vector) or profile at the same path is another search
sed 's/^  liftoff_threshold: .*/  liftoff_threshold: -0.9/' sim_plant/walker/params/walker.yaml >"$tmp/edited.yaml"
cmp -s "$tmp/edited.yaml" sim_plant/walker/params/walker.yaml && fail "the set was not edited"
cp sim_plant/walker/params/walker.yaml "$tmp/set.yaml"
cp profiles/pow.yaml "$tmp/prof.yaml"
mine=(--init "$tmp/set.yaml" --profile "$tmp/prof.yaml" --duration 2 --pop 6 --seed 9 -o "$tmp/e.yaml")
$opt "${mine[@]}" --generations 1 >/dev/null
cp "$tmp/e.yaml.cmaes" "$tmp/e.state"
cp "$tmp/edited.yaml" "$tmp/set.yaml"
st=0; $opt "${mine[@]}" --generations 2 --resume >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "written for another search" "$tmp/err" && cmp -s "$tmp/e.yaml.cmaes" "$tmp/e.state" ||
    fail "resumed with an edited set: exit $st $(cat "$tmp/err")"
cp sim_plant/walker/params/walker.yaml "$tmp/set.yaml"
sed -i 's/^name: .*/name: "POW edited"/' "$tmp/prof.yaml" && build/ankle-profile sign "$tmp/prof.yaml" >/dev/null
st=0; $opt "${mine[@]}" --generations 2 --resume >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "written for another search" "$tmp/err" || fail "resumed with an edited profile: exit $st $(cat "$tmp/err")"
cp profiles/pow.yaml "$tmp/prof.yaml"
$opt "${mine[@]}" --generations 2 --resume >/dev/null || fail "the same set and profile again: not resumed"
# --pop: the default is the state's, another is refused
nopop=(--init sim_plant/walker/params/walker.yaml --profile profiles/pow.yaml --duration 2 --seed 9 -o "$tmp/pop.yaml")
$opt "${nopop[@]}" --generations 1 >/dev/null
lambda=$(sed -n 's/.* --pop \([0-9]*\) .*/\1/p' "$tmp/pop.yaml")
$opt "${nopop[@]}" --generations 2 --pop "$lambda" --resume >/dev/null || fail "--pop $lambda: the state's, refused"
$opt "${nopop[@]}" --generations 3 --resume >/dev/null || fail "no --pop: refused"
st=0; $opt "${nopop[@]}" --generations 4 --pop 7 --resume >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "its search has $lambda candidates a generation, --pop says 7" "$tmp/err" ||
    fail "--pop 7 on a state of $lambda: exit $st $(cat "$tmp/err")"
sed 1d "$tmp/c.state" >"$tmp/old.cmaes" # as an older ankle-walkopt wrote it
cp "$tmp/old.cmaes" "$tmp/old.state"
st=0; $opt "${common[@]}" --generations 4 --state "$tmp/old.cmaes" -o "$tmp/c.yaml" --resume >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "no 'ankle-walkopt state, search ' line" "$tmp/err" && cmp -s "$tmp/old.cmaes" "$tmp/old.state" ||
    fail "a state without its search line: exit $st $(cat "$tmp/err")"

# a different seed explores differently
$opt "${common[@]}" --generations 3 --seed 10 -o "$tmp/d.yaml" >/dev/null
cmp -s <(grep -v '^#' "$tmp/a.yaml") <(grep -v '^#' "$tmp/d.yaml") && fail "seed has no effect"

# the result is a loadable parameter file
build/ankle-sil --plant walker --walker-params "$tmp/a.yaml" --duration 1 --json | grep -q '"walker_params"' ||
    fail "result does not load"

# results that cannot be written: an error naming what and why, non-zero exit
one=(--generations 1 --jobs 1 --pop 2 --duration 1)
if $opt "${common[@]}" "${one[@]}" -o "$tmp/e.yaml" >/dev/full 2>"$tmp/err"; then
    fail "stdout to /dev/full: exit 0"
fi
grep -q 'ankle-walkopt: cannot write standard output: ' "$tmp/err" || fail "stdout to /dev/full: $(cat "$tmp/err")"
# a file size limit makes every write past the first block fail (EFBIG); the
# results are replaced atomically, so the old files must survive untouched
echo "old result" >"$tmp/keep.yaml"
if (ulimit -f 1; trap '' XFSZ; exec $opt "${common[@]}" "${one[@]}" -o "$tmp/keep.yaml") \
    >/dev/null 2>"$tmp/err"; then
    fail "-o past the file size limit: exit 0"
fi
grep -q "cannot write .*keep.yaml: File too large" "$tmp/err" || fail "-o: $(cat "$tmp/err")"
[ "$(cat "$tmp/keep.yaml")" = "old result" ] || fail "-o: the old file was changed"
# a device is never written in place of a result
ln -s /dev/full "$tmp/full.yaml"
if $opt "${common[@]}" "${one[@]}" -o "$tmp/full.yaml" >/dev/null 2>"$tmp/err"; then
    fail "--out on a device: exit 0"
fi
grep -qF "/dev/full is not a regular file" "$tmp/err" || fail "--out on a device: $(cat "$tmp/err")"

if $opt --init /nonexistent.yaml -o "$tmp/x.yaml" 2>"$tmp/err"; then fail "missing init accepted"; fi
grep -q '/nonexistent.yaml: error: cannot open' "$tmp/err" || fail "bad message: $(cat "$tmp/err")"
if $opt --init sim_plant/walker/params/walker.yaml -o "$tmp/x.yaml" --jobs 0 2>/dev/null; then fail "--jobs 0 accepted"; fi
# --out is a folder in every program: here it is refused with the flag to use
if $opt --init sim_plant/walker/params/walker.yaml --out "$tmp/x.yaml" 2>"$tmp/err"; then fail "--out FILE accepted"; fi
grep -q "^ankle-walkopt: --out $tmp/x.yaml: --out is a folder in ankle-ctl's programs; the parameter set is one file: -o FILE$" "$tmp/err" ||
    fail "--out: $(cat "$tmp/err")"
[ "$(wc -l <"$tmp/err")" = 1 ] || fail "--out: more than one message: $(cat "$tmp/err")"
# --push-off-scales: each candidate walks once per scale and costs the mean,
# so the result differs from an unscaled run; the header says how to repeat it
walking=(--init sim_plant/walker/params/walker_pow.yaml --profile profiles/pow.yaml --duration 4 --pop 6 --seed 9)
$opt "${walking[@]}" --generations 2 --jobs 2 --push-off-scales 0.8,1.2 -o "$tmp/s.yaml" >/dev/null
grep -q '^# .*--push-off-scales 0.8,1.2 (any --jobs)' "$tmp/s.yaml" || fail "scales not in the header: $(head -6 "$tmp/s.yaml")"
$opt "${walking[@]}" --generations 2 --jobs 2 -o "$tmp/u.yaml" >/dev/null
cost() { grep -o 'cost [0-9.]*' "$1" | head -n 1; }
[ "$(cost "$tmp/s.yaml")" != "$(cost "$tmp/u.yaml")" ] || fail "push-off scales have no effect on the cost: $(cost "$tmp/s.yaml")"
for bad in 0.8,2 0.4 1,,1 1, x 0.8,0.9,1,1.1,1.2,0.8,0.9,1,1.1; do
    if $opt "${common[@]}" -o "$tmp/x.yaml" --push-off-scales "$bad" 2>"$tmp/err"; then fail "--push-off-scales $bad accepted"; fi
    grep -q "^ankle-walkopt: --push-off-scales $bad: needs 1..8 factors in \[0.5, 1.5\]" "$tmp/err" ||
        fail "--push-off-scales $bad: $(cat "$tmp/err")"
done
# --split-legs: the result holds one reflex per leg, and says how it was made
$opt "${walking[@]}" --generations 1 --jobs 2 --split-legs -o "$tmp/l.yaml" >/dev/null
grep -q '^# .*--split-legs (any --jobs)' "$tmp/l.yaml" || fail "--split-legs not in the header"
[ "$(grep -c 'leg: intact' "$tmp/l.yaml")" -ge 10 ] && [ "$(grep -c 'leg: residual' "$tmp/l.yaml")" -ge 8 ] &&
    ! grep -q '^  - {' <(grep -v 'leg: ' "$tmp/l.yaml") || fail "--split-legs: not one reflex per leg"
# a feed-forward pattern moves by its own steps, so a peak of 0 moves (in
# proportion to its value it would not), and the header says them
sed '$a\  - {states: "11111", target: ta, delay_s: 0, ff_start: 0.5, ff_rise: 0.2, ff_fall: 0.2, ff_peak: 0}' \
    sim_plant/walker/params/walker_pow.yaml >"$tmp/ff.yaml"
ff_peak() { sed -n 's/.*target: ta, .*ff_peak: \([-0-9.e]*\)}.*/\1/p' "$1"; }
for step in 0.0001 0.3; do
    $opt "${walking[@]}" --init "$tmp/ff.yaml" --generations 1 --jobs 2 --ff-peak-step $step -o "$tmp/ff$step.yaml" >/dev/null
    grep -q "^# .*--std-factor 0.05 --ff-timing-step 0.02 --ff-peak-step $step$" "$tmp/ff$step.yaml" ||
        fail "feed-forward steps not in the header: $(head -6 "$tmp/ff$step.yaml")"
done
awk -v s="$(ff_peak "$tmp/ff0.0001.yaml")" -v b="$(ff_peak "$tmp/ff0.3.yaml")" \
    'BEGIN { exit !(s != "" && b != "" && s * s < 1e-6 && b * b > 1e-4) }' ||
    fail "feed-forward peak after one generation: $(ff_peak "$tmp/ff0.0001.yaml") with step 0.0001, $(ff_peak "$tmp/ff0.3.yaml") with 0.3"
ff_start() { sed -n 's/.*target: ta, .*ff_start: \([-0-9.e]*\),.*/\1/p' "$1"; }
$opt "${walking[@]}" --init "$tmp/ff.yaml" --generations 1 --jobs 2 --ff-timing-step 0.0001 -o "$tmp/fft.yaml" >/dev/null
awk -v s="$(ff_start "$tmp/fft.yaml")" -v b="$(ff_start "$tmp/ff0.3.yaml")" \
    'BEGIN { exit !(s != "" && b != "" && (s - 0.5)^2 < 1e-6 && (b - 0.5)^2 > 1e-6) }' ||
    fail "feed-forward start after one generation: $(ff_start "$tmp/fft.yaml") with step 0.0001, $(ff_start "$tmp/ff0.3.yaml") with 0.02"
! grep -q -- '--ff-' "$tmp/u.yaml" || fail "the steps of patterns the set has not are in its header"
st=0; $opt "${walking[@]}" --init "$tmp/ff.yaml" --generations 2 --jobs 2 --ff-peak-step 0.3001 -o "$tmp/ff0.3.yaml" --resume \
    >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "written for another search" "$tmp/err" || fail "resumed with another feed-forward step: exit $st $(cat "$tmp/err")"
$opt "${walking[@]}" --init "$tmp/ff.yaml" --generations 2 --jobs 2 --ff-peak-step 0.3 -o "$tmp/ff0.3.yaml" --resume >/dev/null ||
    fail "the same feed-forward step: not resumed"
# a passive foot has no push-off to scale: refused before any candidate runs
if $opt --init sim_plant/walker/params/walker_pass.yaml --profile profiles/pass.yaml -o "$tmp/p.yaml" \
    --push-off-scales 0.8,1.2 2>"$tmp/err"; then fail "scales on a passive profile accepted"; fi
grep -q "profiles/pass.yaml has no push-off pattern" "$tmp/err" || fail "passive: $(cat "$tmp/err")"
[ ! -e "$tmp/p.yaml" ] || fail "passive: a result was written"
# a scale the device would refuse for this profile: refused before any candidate runs
sed -e 's/peak: 0.4871}/peak: 1.8}/' -e '/^# crc32/d' profiles/pow.yaml >"$tmp/hot.yaml"
build/ankle-profile sign "$tmp/hot.yaml" >/dev/null
if $opt --init sim_plant/walker/params/walker_pow.yaml --profile "$tmp/hot.yaml" -o "$tmp/h.yaml" \
    --push-off-scales 1,1.2 2>"$tmp/err"; then fail "a scale past the profile's limit accepted"; fi
grep -q "hot.yaml scaled by 1.2: pattern peak above the profile's torque limit" "$tmp/err" || fail "hot: $(cat "$tmp/err")"
[ ! -e "$tmp/h.yaml" ] || fail "hot: a result was written"
# --init-speeds and --sensor-noise: every candidate walks once per starting
# speed (and per scale), each walk with its own noise stream; both change the
# cost, and the header says how to repeat the run
$opt "${walking[@]}" --generations 2 --jobs 2 --init-speeds 1.1,1.5 -o "$tmp/v.yaml" >/dev/null
grep -q '^# .*--init-speeds 1.1,1.5 (any --jobs)' "$tmp/v.yaml" || fail "speeds not in the header: $(head -6 "$tmp/v.yaml")"
[ "$(cost "$tmp/v.yaml")" != "$(cost "$tmp/u.yaml")" ] || fail "starting speeds have no effect on the cost"
$opt "${walking[@]}" --generations 2 --jobs 1 --push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 --sensor-noise 1 -o "$tmp/n1.yaml" >/dev/null
$opt "${walking[@]}" --generations 2 --jobs 3 --push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 --sensor-noise 1 -o "$tmp/n3.yaml" >/dev/null
grep -q '^# .*--push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 --sensor-noise 1 (any --jobs)' "$tmp/n1.yaml" ||
    fail "noise not in the header: $(head -6 "$tmp/n1.yaml")"
cmp -s <(grep -v '^#' "$tmp/n1.yaml") <(grep -v '^#' "$tmp/n3.yaml") || fail "with noise, jobs 1 and 3 differ"
$opt "${walking[@]}" --generations 2 --jobs 2 --push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 -o "$tmp/n0.yaml" >/dev/null
[ "$(cost "$tmp/n1.yaml")" != "$(cost "$tmp/n0.yaml")" ] || fail "sensor noise has no effect on the cost"
$opt "${walking[@]}" --generations 2 --jobs 2 --push-off-scales 0.8,1.2 --init-speeds 1.1 -o "$tmp/n2.yaml" >/dev/null
[ "$(cost "$tmp/n2.yaml")" != "$(cost "$tmp/n0.yaml")" ] || fail "the second starting speed is not walked"
# the noise streams follow the generation: a resumed noisy run is the run that did not stop
$opt "${walking[@]}" --generations 1 --jobs 2 --push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 --sensor-noise 1 -o "$tmp/n4.yaml" >/dev/null
$opt "${walking[@]}" --generations 2 --jobs 2 --push-off-scales 0.8,1.2 --init-speeds 1.1,1.5 --sensor-noise 1 -o "$tmp/n4.yaml" --resume >/dev/null
cmp -s <(grep -v '^#' "$tmp/n1.yaml") <(grep -v '^#' "$tmp/n4.yaml") || fail "a resumed noisy run differs"
for bad in 0.4 2.1 1.1,,1.5 1.3, x 1,1,1,1,1,1,1,1,1; do
    if $opt "${common[@]}" -o "$tmp/x.yaml" --init-speeds "$bad" 2>"$tmp/err"; then fail "--init-speeds $bad accepted"; fi
    grep -q "^ankle-walkopt: --init-speeds $bad: needs 1..8 speeds in \[0.5, 2\] m/s" "$tmp/err" ||
        fail "--init-speeds $bad: $(cat "$tmp/err")"
done
for bad in -1 11 nan; do
    if $opt "${common[@]}" -o "$tmp/x.yaml" --sensor-noise "$bad" 2>"$tmp/err"; then fail "--sensor-noise $bad accepted"; fi
    grep -q "^ankle-walkopt: --sensor-noise needs a level in \[0, 10\], got '$bad'$" "$tmp/err" ||
        fail "--sensor-noise $bad: $(cat "$tmp/err")"
done
echo "test_walkopt: ok"
