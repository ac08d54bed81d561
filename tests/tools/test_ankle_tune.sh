#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-tune: the same seed gives byte-identical profiles whatever the number
# of worker processes and across the ranks of mpirun, also with cases; a resumed run equals one
# that did not stop; the tuned profile passes ankle-profile check, names its
# provenance and costs less than its base; the report is drawn; bad input is
# refused with where and why.
set -euo pipefail
cd "$(dirname "$0")/../.."
tune=build/ankle-tune
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
base_cost() { sed -n 's/.*; base cost \([0-9.]*\)$/\1/p' "$1"; }
base=(--profile profiles/pow.yaml --walker sim_plant/walker/params/walker_pow.yaml)
small=(--seeds 2 --rounds 1 --population 6 --evaluation 10 --no-report)
obj=profiles/objectives/mc.yaml

$tune $obj "${base[@]}" "${small[@]}" --generations 2 --jobs 1 -o "$tmp/a" >"$tmp/a.log"
$tune $obj "${base[@]}" "${small[@]}" --generations 2 --jobs 3 -o "$tmp/b" >"$tmp/b.log"
cmp "$tmp/a/profile.yaml" "$tmp/b/profile.yaml" || fail "jobs 1 and 3 give different profiles"
cmp "$tmp/a/walker.yaml" "$tmp/b/walker.yaml" || fail "jobs 1 and 3 give different walker sets"
grep -q 'round 1/1 gen   2/2  best' "$tmp/a.log" || fail "no progress line: $(cat "$tmp/a.log")"

# Open MPI: three ranks on this machine (shared memory only: no network is needed)
[ "$(id -u)" -eq 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun --oversubscribe --mca btl self,vader -np 3 \
    $tune $obj "${base[@]}" "${small[@]}" --generations 2 -o "$tmp/m" >"$tmp/m.log" 2>&1 ||
    fail "mpirun: $(cat "$tmp/m.log")"
grep -q '3 rank(s)' "$tmp/m.log" || fail "mpirun did not run three ranks: $(cat "$tmp/m.log")"
cmp "$tmp/a/profile.yaml" "$tmp/m/profile.yaml" || fail "mpirun and the local run differ"
cmp "$tmp/a/walker.yaml" "$tmp/m/walker.yaml" || fail "mpirun and the local run differ (walker)"
cmp "$tmp/a/seeds.csv" "$tmp/m/seeds.csv" || fail "mpirun and the local run differ (seeds.csv)"
[ "$(grep -c '^1,[0-9]*,' "$tmp/a/seeds.csv")" -eq 2 ] && [ "$(grep -c '^1,best,' "$tmp/a/seeds.csv")" -eq 1 ] ||
    fail "seeds.csv: not one row per seed and the best: $(cat "$tmp/a/seeds.csv")"
cmp "$tmp/a/validation.csv" "$tmp/m/validation.csv" || fail "mpirun and the local run differ (validation.csv)"
cmp "$tmp/a/cases.csv" "$tmp/m/cases.csv" || fail "mpirun and the local run differ (cases.csv)"
# in the objective's one case each pair costs what the search found
[ "$(awk -F, 'NR > 2 { printf "%s %s %s ", $1, $5, $7 }' "$tmp/a/cases.csv")" = \
    "$(awk -F, 'NR > 1 { printf "%s %s %s ", $2, $3, $5 }' "$tmp/a/seeds.csv")" ] ||
    fail "cases.csv against seeds.csv: $(cat "$tmp/a/cases.csv" "$tmp/a/seeds.csv")"

# each seed's best pair beside the run's best: the seed that kept the lowest cost has its body
seeds_of() { awk -F, 'NR > 1 && $2 != "best" { print $2 }' "$1/seeds.csv"; }
for s in $(seeds_of "$tmp/a"); do
    build/ankle-profile check "$tmp/a/seeds/$s/profile.yaml" >/dev/null || fail "seed $s's profile fails check"
    [ -s "$tmp/a/seeds/$s/walker.yaml" ] || fail "seed $s has no walker set"
    grep -q "^# This is seed $s's best of round 1" "$tmp/a/seeds/$s/profile.yaml" || fail "seed $s's header"
done
lowest=$(awk -F, 'NR > 1 && $2 != "best" { print $3, $2 }' "$tmp/a/seeds.csv" | sort -g | head -n 1 | cut -d' ' -f2)
cmp -s <(grep -v '^#' "$tmp/a/profile.yaml") <(grep -v '^#' "$tmp/a/seeds/$lowest/profile.yaml") ||
    fail "the run's best is not seed $lowest's best"
# the validation: the base and each seed's pair in each of the four held-out cases
[ "$(head -n 1 "$tmp/a/validation.csv" | cut -d, -f1-6)" = "pair,init_speed_m_s,push_off_scale,outcome,cost,walked" ] ||
    fail "validation.csv's header: $(head -n 1 "$tmp/a/validation.csv")"
[ "$(sed 1d "$tmp/a/validation.csv" | cut -d, -f1-3 | tr '\n' ' ')" = \
    "$(for p in base $(seeds_of "$tmp/a") best; do printf '%s,1.1,1 %s,1.2,1 %s,1,0.95 %s,1,1.05 ' $p $p $p $p; done)" ] ||
    fail "validation.csv's rows: $(cat "$tmp/a/validation.csv")"
[ "$(awk -F, '$1 == "base" { print $5 }' "$tmp/a/validation.csv" | sort -u | wc -l)" -eq 4 ] ||
    fail "the base costs the same in the four cases: they did not run as labelled"
! sed 1d "$tmp/a/validation.csv" | cut -d, -f4 | grep -qvx 'walked\|did-not-walk\|not-run' ||
    fail "validation.csv's outcomes: $(cat "$tmp/a/validation.csv")"
grep -q '^ankle-tune: validation, 4 case(s) the search did not see, 10 s each; walked: base [0-4]/4 seed .* best [0-4]/4$' "$tmp/a.log" ||
    fail "no validation line: $(grep validation "$tmp/a.log")"
# in the one case the search saw, each pair costs what the search found: the rows are those pairs' runs
{ cat $obj; echo 'validation: [{}]'; } >"$tmp/seen.yaml"
$tune "$tmp/seen.yaml" "${base[@]}" "${small[@]}" --generations 2 --jobs 2 -o "$tmp/vs" >"$tmp/vs.log"
cmp "$tmp/a/seeds.csv" "$tmp/vs/seeds.csv" || fail "the validation changed the search"
[ "$(awk -F, 'NR > 2 { printf "%s %s ", $1, $5 }' "$tmp/vs/validation.csv")" = \
    "$(awk -F, 'NR > 1 && $2 != "best" { printf "%s %s ", $2, $3 }' "$tmp/a/seeds.csv";
       awk -F, '$2 == "best" { printf "best %s ", $3 }' "$tmp/a/seeds.csv")" ] &&
    awk -F, -v b="$(base_cost "$tmp/vs.log")" 'NR == 2 { d = $5 - b; exit !($1 == "base" && d < 1e-4 && d > -1e-4) }' \
        "$tmp/vs/validation.csv" ||
    fail "validation in the tuned case: $(cat "$tmp/vs/validation.csv") against $(cat "$tmp/a/seeds.csv"), base $(base_cost "$tmp/vs.log")"

# tune: split_legs: every reflex both legs share becomes one per leg before
# the search; the split base walks as the shared one does (the same base
# cost) with more numbers to tune, and the tuned set keeps one per leg
sed -e 's/, split_legs: true//' -e 's/, feedforward: true//' $obj >"$tmp/shared.yaml" # (neither)
sed 's/walker: true}/walker: true, split_legs: true}/' "$tmp/shared.yaml" >"$tmp/split.yaml"
! grep -q 'split_legs\|feedforward' "$tmp/shared.yaml" && grep -q 'split_legs: true}' "$tmp/split.yaml" ||
    fail "the shared and split copies of $obj"
for legs in shared split; do
    $tune "$tmp/$legs.yaml" "${base[@]}" "${small[@]}" --generations 1 --jobs 2 -o "$tmp/$legs" \
        >"$tmp/$legs.log"
done
cmp -s <(grep '^base,' "$tmp/split/validation.csv") <(grep '^base,' "$tmp/shared/validation.csv") ||
    fail "split, the base walks otherwise than shared: $(grep '^base,' "$tmp/split/validation.csv")"
[ "$(base_cost "$tmp/split.log")" = "$(base_cost "$tmp/shared.log")" ] ||
    fail "split, the base costs $(base_cost "$tmp/split.log"), shared $(base_cost "$tmp/shared.log")"
grep -q "^# Base profile .*, walker set .* split per leg (the objective's tune: split_legs);" \
    "$tmp/split/walker.yaml" && ! grep -q "split per leg" "$tmp/shared/walker.yaml" ||
    fail "the split is not in the tuned set's header: $(grep '^# Base' "$tmp/split/walker.yaml")"
numbers() { sed -n '1s/.*: \([0-9]*\) numbers (.*/\1/p' "$1"; }
[ "$(numbers "$tmp/split.log")" -gt "$(numbers "$tmp/shared.log")" ] ||
    fail "split, $(numbers "$tmp/split.log") numbers to tune, shared $(numbers "$tmp/shared.log")"
grep -q 'leg: intact' "$tmp/split/walker.yaml" && grep -q 'leg: residual' "$tmp/split/walker.yaml" ||
    fail "split, the tuned set has no per-leg reflexes"
! grep -q 'leg:' "$tmp/shared/walker.yaml" || fail "shared, the tuned set has per-leg reflexes"

# tune: feedforward: a feed-forward excitation with peak 0 for each of the
# set's seven muscles before the search; the base walks as it did (the same
# base cost), with their 28 numbers to tune, and the tuned set keeps them
sed 's/walker: true}/walker: true, feedforward: true}/' "$tmp/shared.yaml" >"$tmp/ff.yaml"
grep -q 'feedforward: true}' "$tmp/ff.yaml" || fail "the feed-forward copy of $obj"
$tune "$tmp/ff.yaml" "${base[@]}" "${small[@]}" --generations 1 --jobs 2 -o "$tmp/ff" >"$tmp/ff.log"
cmp -s <(grep '^base,' "$tmp/ff/validation.csv") <(grep '^base,' "$tmp/shared/validation.csv") ||
    fail "feed-forward, the base walks otherwise: $(grep '^base,' "$tmp/ff/validation.csv")"
[ "$(base_cost "$tmp/ff.log")" = "$(base_cost "$tmp/shared.log")" ] ||
    fail "feed-forward, the base costs $(base_cost "$tmp/ff.log"), without $(base_cost "$tmp/shared.log")"
[ "$(numbers "$tmp/ff.log")" -eq $(($(numbers "$tmp/shared.log") + 28)) ] ||
    fail "feed-forward, $(numbers "$tmp/ff.log") numbers to tune, without $(numbers "$tmp/shared.log")"
grep -q "^# Base profile .*, walker set .* with feed-forward excitations (the objective's tune: feedforward);" \
    "$tmp/ff/walker.yaml" && ! grep -q "feed-forward" "$tmp/shared/walker.yaml" ||
    fail "the feed-forward is not in the tuned set's header: $(grep '^# Base' "$tmp/ff/walker.yaml")"
[ "$(grep -c 'ff_peak' "$tmp/ff/walker.yaml")" -eq 7 ] && [ "$(grep -c 'ff_peak' "$tmp/shared/walker.yaml")" -eq 0 ] ||
    fail "feed-forward, the tuned set has $(grep -c 'ff_peak' "$tmp/ff/walker.yaml") patterns"

# cases: every candidate walks in each, and its cost is theirs together; the
# runs spread over the jobs and the ranks and the result stays the same
{ cat $obj; echo 'cases: [{}, {init_speed_m_s: 1.3}]'; echo 'validation: [{init_speed_m_s: 1.3}, {push_off_scale: 1.05}]'; } >"$tmp/cases.yaml"
{ cat $obj; echo 'cases: [{}]'; } >"$tmp/one_case.yaml"
$tune "$tmp/cases.yaml" "${base[@]}" "${small[@]}" --generations 2 --jobs 2 -o "$tmp/c" >"$tmp/c.log"
grep -q '10 s per candidate in each of 2 case(s)' "$tmp/c.log" || fail "two cases: $(head -n 1 "$tmp/c.log")"
mpirun --oversubscribe --mca btl self,vader -np 3 \
    $tune "$tmp/cases.yaml" "${base[@]}" "${small[@]}" --generations 2 -o "$tmp/cm" >"$tmp/cm.log" 2>&1 ||
    fail "mpirun with cases: $(cat "$tmp/cm.log")"
cmp "$tmp/c/profile.yaml" "$tmp/cm/profile.yaml" || fail "with cases, mpirun and the local run differ"
cmp "$tmp/c/seeds.csv" "$tmp/cm/seeds.csv" || fail "with cases, mpirun and the local run differ (seeds.csv)"
cmp "$tmp/c/cases.csv" "$tmp/cm/cases.csv" || fail "with cases, mpirun and the local run differ (cases.csv)"
# cases.csv: each pair in each case; seeds.csv's metabolic cost is the mean of a seed's two
[ "$(sed 1d "$tmp/c/cases.csv" | cut -d, -f1-3 | tr '\n' ' ')" = \
    "$(for p in base $(seeds_of "$tmp/c") best; do printf '%s,1,1 %s,1.3,1 ' $p $p; done)" ] ||
    fail "cases.csv's rows: $(cat "$tmp/c/cases.csv")"
grep -q '^ankle-tune: the objective.s 2 case(s), 10 s each; walked: base [0-2]/2 seed .* best [0-2]/2$' "$tmp/c.log" ||
    fail "no line for the objective's cases: $(grep case "$tmp/c.log")"
# (Wang 2012's and Uchida 2016's: seeds.csv's columns 5 and 20, cases.csv's 7 and 22)
[ "$(head -n 1 "$tmp/c/seeds.csv" | cut -d, -f5,20,21)" = \
    "metabolic_j_per_kg_m,metabolic_uchida2016_j_per_kg_m,metabolic_uchida2016_net_j_per_kg_m" ] ||
    fail "seeds.csv's metabolic columns: $(head -n 1 "$tmp/c/seeds.csv")"
for cols in 5:7 20:22; do
    awk -F, -v s_col="${cols%:*}" -v c_col="${cols#*:}" 'FNR == 1 { next }
         NR == FNR { if ($2 != "best") { seeds[$2] = $s_col; n++ }; next }
         ($1 in seeds) { sum[$1] += $c_col; k[$1]++ }
         END { for (s in seeds) { d = sum[s] / k[s] - seeds[s]; if (k[s] != 2 || d > 2e-6 || d < -2e-6 || seeds[s] <= 0) exit 1 }
               exit n != 2 }' "$tmp/c/seeds.csv" "$tmp/c/cases.csv" ||
        fail "seeds.csv's metabolic costs (columns $cols) are not the means of cases.csv's: $(cat "$tmp/c/seeds.csv" "$tmp/c/cases.csv")"
done
# Uchida 2016 without the basal rate: its 1.2 W/kg less per metre walked (columns 22, 23; speed 13)
awk -F, 'NR > 1 && $6 == 1 { d = $22 - $23 - 1.2 / $13; n++; if (d > 1e-4 || d < -1e-4) exit 1 } END { exit !n }' "$tmp/c/cases.csv" ||
    fail "Uchida 2016 with and without the basal rate: $(cut -d, -f1-3,13,22,23 "$tmp/c/cases.csv")"
base_in() { grep "^base,$2," "$1/cases.csv" | cut -d, -f6-; } # its measures (the cost's weights are the run's)
[ "$(base_in "$tmp/c" 1,1)" = "$(base_in "$tmp/a" 1,1)" ] && [ "$(base_in "$tmp/c" 1,1)" != "$(base_in "$tmp/c" 1.3,1)" ] ||
    fail "the base's runs are not labelled with their cases: $(grep '^base,' "$tmp/c/cases.csv" "$tmp/a/cases.csv")"
# a validation case that is one of the objective's: each pair's run again, the same numbers
[ "$(grep ',1\.3,1,' "$tmp/c/validation.csv")" = "$(grep ',1\.3,1,' "$tmp/c/cases.csv")" ] &&
    [ "$(grep -c ',1,1\.05,' "$tmp/c/validation.csv")" -eq 4 ] ||
    fail "validation.csv against cases.csv: $(cat "$tmp/c/validation.csv" "$tmp/c/cases.csv")"
[ "$(base_cost "$tmp/c.log")" != "$(base_cost "$tmp/a.log")" ] ||
    fail "the second case did not change the base cost: $(base_cost "$tmp/c.log")"
$tune "$tmp/one_case.yaml" "${base[@]}" "${small[@]}" --generations 2 --jobs 1 -o "$tmp/o" >/dev/null
cmp "$tmp/a/seeds.csv" "$tmp/o/seeds.csv" || fail "cases: [{}] is not the default"
# the validation is no part of the search: a finished run resumed with another writes its own
{ cat "$tmp/one_case.yaml"; echo 'validation: []'; } >"$tmp/no_validation.yaml"
$tune "$tmp/no_validation.yaml" "${base[@]}" "${small[@]}" --generations 2 -o "$tmp/o" --resume >"$tmp/o.log"
[ ! -e "$tmp/o/validation.csv" ] && ! grep -q validation "$tmp/o.log" || fail "validation: [] left a validation"
cmp "$tmp/a/cases.csv" "$tmp/o/cases.csv" || fail "the resumed run without validation: another cases.csv"
cmp "$tmp/a/seeds.csv" "$tmp/o/seeds.csv" || fail "the resumed run without validation differs"
$tune "$tmp/cases.yaml" "${base[@]}" "${small[@]}" --generations 1 --jobs 2 -o "$tmp/cr" >/dev/null
$tune "$tmp/cases.yaml" "${base[@]}" "${small[@]}" --generations 2 --jobs 2 -o "$tmp/cr" --resume >/dev/null
cmp "$tmp/c/seeds.csv" "$tmp/cr/seeds.csv" || fail "with cases, the resumed run differs"
st=0; $tune $obj "${base[@]}" "${small[@]}" --generations 3 -o "$tmp/c" --resume >/dev/null 2>"$tmp/err" || st=$?
[ $st -ne 0 ] && grep -q 'state.tune: written for another' "$tmp/err" ||
    fail "a state written with two cases resumed with one: exit $st $(cat "$tmp/err")"
cmp "$tmp/c/cases.csv" "$tmp/cm/cases.csv" || fail "a refused resume did not keep the run's cases.csv"
{ cat $obj; echo 'cases: [{push_off_scale: 1.2}]'; } >"$tmp/scaled.yaml"
st=0; $tune "$tmp/scaled.yaml" --profile profiles/pass.yaml --walker sim_plant/walker/params/walker_pass.yaml \
    "${small[@]}" --generations 1 -o "$tmp/s" >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q "scaled.yaml: case 1: push_off_scale 1.2: profiles/pass.yaml has no push-off pattern" "$tmp/err" ||
    fail "a case the base cannot take: exit $st $(cat "$tmp/err")"

# a passive base: the push-off cases of the validation are left out, and said so
$tune profiles/objectives/pass.yaml --profile profiles/pass.yaml --walker sim_plant/walker/params/walker_pass.yaml \
    --seeds 1 --rounds 1 --population 2 --generations 1 --evaluation 4 --no-report -o "$tmp/pv" >"$tmp/pv.log"
grep -q 'validation: 2 push-off case(s) left out: profiles/pass.yaml cannot take them' "$tmp/pv.log" &&
    [ "$(sed 1d "$tmp/pv/validation.csv" | cut -d, -f2,3 | sort -u | tr '\n' ' ')" = "1.1,1 1.2,1 " ] ||
    fail "PASS's validation: $(cat "$tmp/pv.log" "$tmp/pv/validation.csv")"

st=0; mpirun --oversubscribe --mca btl self,vader -np 2 \
    $tune $obj "${base[@]}" "${small[@]}" --generations 1 --jobs 2 -o "$tmp/j" >/dev/null 2>"$tmp/err" || st=$?
[ $st -ne 0 ] && grep -q -- '--jobs under mpirun' "$tmp/err" || fail "--jobs under mpirun: exit $st $(cat "$tmp/err")"

# a resumed run equals the one that did not stop
$tune $obj "${base[@]}" "${small[@]}" --generations 1 -o "$tmp/r" >/dev/null
$tune $obj "${base[@]}" "${small[@]}" --generations 2 -o "$tmp/r" --resume >/dev/null
cmp "$tmp/a/profile.yaml" "$tmp/r/profile.yaml" || fail "the resumed run differs"
cmp "$tmp/a/seeds.csv" "$tmp/r/seeds.csv" || fail "the resumed run's seeds differ"
# across a round boundary: the second round starts from where the first left
# (tolerance 0: a round that improves at all goes on to the next; seed 5's
# first generation finds a better point from the shipped POW pair, with the
# feed-forward excitations that round 2 then starts from)
tol0=$tmp/mc_tol0.yaml
sed 's/tolerance: [0-9.]*/tolerance: 0/' $obj >"$tol0"
grep -q 'feedforward: true' "$tol0" || fail "the round-boundary objective has no feed-forward"
round_seed=(--seed 5)
$tune "$tol0" "${base[@]}" "${small[@]}" "${round_seed[@]}" --rounds 2 --generations 1 -o "$tmp/u" >"$tmp/u.log"
grep -q 'round 2/2 gen   1/1' "$tmp/u.log" || fail "the two-round run stopped after one: $(cat "$tmp/u.log")"
[ "$(ls "$tmp/u/seeds" | tr '\n' ' ')" = "$(seeds_of "$tmp/u" | tr '\n' ' ')" ] ||
    fail "seeds/ holds other than the last round's: $(ls "$tmp/u/seeds"), seeds.csv $(seeds_of "$tmp/u")"
# and a round that improves the cost by less than the tolerance ends the run
sed 's/tolerance: [0-9.]*/tolerance: 1/' $obj >"$tmp/mc_tol1.yaml"
$tune "$tmp/mc_tol1.yaml" "${base[@]}" "${small[@]}" --rounds 2 --generations 1 -o "$tmp/w" >"$tmp/w.log"
grep -q 'round 1 improved the cost by less than 100 %: done' "$tmp/w.log" && ! grep -q 'round 2/2' "$tmp/w.log" ||
    fail "tolerance 1 did not stop the run after round 1: $(cat "$tmp/w.log")"
$tune "$tol0" "${base[@]}" "${small[@]}" "${round_seed[@]}" --generations 1 -o "$tmp/v" >/dev/null
$tune "$tol0" "${base[@]}" "${small[@]}" "${round_seed[@]}" --rounds 2 --generations 1 -o "$tmp/v" --resume >/dev/null
cmp "$tmp/u/profile.yaml" "$tmp/v/profile.yaml" || fail "resumed at a round boundary, it differs"
# a damaged state is refused
printf ' ' >>"$tmp/v/state.tune"
st=0; $tune "$tol0" "${base[@]}" "${small[@]}" "${round_seed[@]}" --rounds 3 --generations 1 -o "$tmp/v" --resume \
    >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 1 ] && grep -q 'state.tune: cut short or changed' "$tmp/err" || fail "damaged state: exit $st $(cat "$tmp/err")"
# a state for other inputs is refused
if $tune $obj "${base[@]}" "${small[@]}" --generations 3 --seed 5 -o "$tmp/r" --resume \
    >/dev/null 2>"$tmp/err"; then
    fail "resume with another seed: exit 0"
fi
grep -q 'state.tune: written for another' "$tmp/err" || fail "resume: $(cat "$tmp/err")"

# the tuned profile: loads, is named after the objective, says where it came from, is better
build/ankle-profile check "$tmp/a/profile.yaml" >/dev/null || fail "the tuned profile fails check"
grep -q '^name: "MC tuned"' "$tmp/a/profile.yaml" || fail "the profile is not named after the objective"
grep -q '^description: "tuned by ankle-tune for MC from \\"POW\\""' "$tmp/a/profile.yaml" ||
    fail "the description does not name the base: $(grep description "$tmp/a/profile.yaml")"
grep -q '^# Reproduce: ankle-tune profiles/objectives/mc.yaml --profile profiles/pow.yaml' \
    "$tmp/a/profile.yaml" || fail "no provenance: $(head -12 "$tmp/a/profile.yaml")"
cost() { sed -n "s/^# $1: cost \([0-9.]*\),.*/\1/p" "$tmp/a/profile.yaml"; }
awk -v b="$(cost Base)" -v t="$(cost Tuned)" 'BEGIN { exit !(t < b) }' ||
    fail "tuned cost $(cost Tuned) is not below the base's $(cost Base)"
cmp -s <(grep -v '^#' "$tmp/a/profile.yaml" | sed 1,4d) <(grep -v '^#' profiles/pow.yaml | sed 1,4d) &&
    fail "the tuned profile is the base"
[ "$(wc -l <"$tmp/a/progress.csv")" -eq 3 ] || fail "progress.csv: $(cat "$tmp/a/progress.csv")"

# the report: the sibling programs draw it
$tune $obj "${base[@]}" --seeds 1 --rounds 1 --population 3 --generations 1 --evaluation 8 \
    --check 8 -o "$tmp/p" >"$tmp/p.log" || fail "report run: $(cat "$tmp/p.log")"
for f in progress.svg torque.svg report.svg report.html before/log.csv after/log.csv; do
    [ -s "$tmp/p/$f" ] || fail "no $f: $(cat "$tmp/p.log")"
done
grep -q '"outcome": "walked"' "$tmp/p/before.json" || fail "the base did not walk 8 s"
grep -q '<svg' "$tmp/p/progress.svg" || fail "progress.svg is not an SVG"
# the robustness runs: both pairs at each value, what became of each
perturbed() { # CSV COLUMN "V V V V" OUTCOMES -> fails unless its rows are base and tuned at each V
    local rows="" p v
    for p in base tuned; do for v in $3; do rows+="$p,$v "; done; done
    [ "$(head -n 1 "$tmp/p/$1")" = "pair,$2,outcome" ] &&
        [ "$(sed 1d "$tmp/p/$1" | cut -d, -f1,2 | tr '\n' ' ')" = "$rows" ] &&
        ! sed 1d "$tmp/p/$1" | cut -d, -f3 | grep -qvx "$4" || fail "$1: $(cat "$tmp/p/$1")"
}
perturbed robustness.csv push_off_scale "0.8 0.9 1.1 1.2" 'walked\|fell\|fault\|refused'
# the shipped POW pair walks at every scale (test_patient_robustness.sh, 30 s)
[ "$(grep -c '^base,.*,walked$' "$tmp/p/robustness.csv")" -eq 4 ] || fail "the base fell: $(cat "$tmp/p/robustness.csv")"
grep -q 'robustness over 8 s with the push-off scaled, tuned: x0.8 [a-z]* x0.9' "$tmp/p.log" ||
    fail "no robustness line: $(grep robustness "$tmp/p.log")"
# and both pairs from starts within 3 % of the model's: the shipped POW pair walks from each
perturbed starts.csv init_speed_m_s "0.97 0.99 1.01 1.03" 'walked\|fell\|fault'
[ "$(grep -c '^base,.*,walked$' "$tmp/p/starts.csv")" -eq 4 ] || fail "the base fell: $(cat "$tmp/p/starts.csv")"
grep -q 'robustness over 8 s from other starts, tuned: 0.97 m/s [a-z]* 0.99 m/s' "$tmp/p.log" ||
    fail "no starts line: $(grep robustness "$tmp/p.log")"
for v in 0.97 0.99 1.01 1.03; do # each pair's run was given its start
    [ "$(grep -c -- "--duration 8 --init-speed $v > /dev/null\$" "$tmp/p.log")" -eq 2 ] ||
        fail "the runs from $v m/s: $(grep -- --init-speed "$tmp/p.log")"
done
# a passive foot has no push-off to scale: no run, and said so
build/ankle-tune profiles/objectives/pass.yaml --profile profiles/pass.yaml \
    --walker sim_plant/walker/params/walker_pass.yaml --seeds 1 --rounds 1 --population 3 \
    --generations 1 --evaluation 8 --check 8 -o "$tmp/q" >"$tmp/q.log" || fail "PASS report run: $(cat "$tmp/q.log")"
[ "$(sed 1d "$tmp/q/robustness.csv" | cut -d, -f3 | sort -u)" = no-push-off ] ||
    fail "PASS's robustness.csv: $(cat "$tmp/q/robustness.csv")"
[ "$(grep -c '^base,.*,walked$' "$tmp/q/starts.csv")" -eq 4 ] || fail "PASS's starts.csv: $(cat "$tmp/q/starts.csv")"

# bad input: where and why, exit 1; bad usage: exit 2
printf 'format: 1\nname: X\nspeed_m_s: 1.3\nweights: {metabolic: 1, joy: 2}\n' >"$tmp/bad.yaml"
st=0; $tune "$tmp/bad.yaml" "${base[@]}" -o "$tmp/x" 2>"$tmp/err" || st=$?
[ $st -eq 1 ] || fail "bad objective: exit $st"
grep -q "bad.yaml:4:25: error: unknown key 'joy' in weights" "$tmp/err" || fail "bad objective: $(cat "$tmp/err")"
st=0; $tune $obj --profile profiles/pow.yaml -o "$tmp/x" 2>/dev/null || st=$?
[ $st -eq 2 ] || fail "no --walker: exit $st"
st=0; $tune $obj "${base[@]}" -o "$tmp/x" --seeds 99 2>/dev/null || st=$?
[ $st -eq 2 ] || fail "--seeds 99: exit $st"
# a folder that cannot be made
st=0; $tune $obj "${base[@]}" "${small[@]}" --generations 1 -o /proc/none 2>"$tmp/err" >/dev/null || st=$?
[ $st -eq 1 ] && grep -q 'cannot create /proc/none' "$tmp/err" || fail "-o /proc/none: exit $st $(cat "$tmp/err")"
# the control is POW's objective with the variants' search (their optimiser
# line, its own seed, their one case and feed-forward excitations);
# test_tune_objective loads every shipped file
for f in profiles/objectives/*.yaml; do
    grep -qF "\"$f\"" tests/sim_plant/tune/test_tune_objective.c || fail "$f is not loaded by test_tune_objective"
done
key() { grep "^$1:" "$2"; }
for k in speed_m_s evaluation_s weights bounds; do
    [ "$(key $k profiles/objectives/pow.yaml)" = "$(key $k profiles/objectives/pow_continued.yaml)" ] ||
        fail "pow_continued.yaml's $k is not POW's"
done
[ "$(key tune profiles/objectives/pow.yaml | sed 's/}$/, feedforward: true}/')" = "$(key tune profiles/objectives/pow_continued.yaml)" ] ||
    fail "pow_continued.yaml does not move what POW moves and the feed-forward excitations: $(key tune profiles/objectives/pow_continued.yaml)"
search() { key optimiser "$1" | sed 's/seed: [0-9]*,//'; }
for v in mc ijl rjl irjl dynbal; do
    [ "$(search profiles/objectives/$v.yaml)" = "$(search profiles/objectives/pow_continued.yaml)" ] ||
        fail "$v.yaml's search is not the control's: $(key optimiser profiles/objectives/$v.yaml)"
    [ "$(key cases profiles/objectives/$v.yaml)" = "$(key cases profiles/objectives/pow_continued.yaml)" ] ||
        fail "$v.yaml's cases are not the control's"
    [ "$(key tune profiles/objectives/$v.yaml)" = "$(key tune profiles/objectives/pow_continued.yaml)" ] ||
        fail "$v.yaml moves other numbers than the control: $(key tune profiles/objectives/$v.yaml)"
done
echo "test_ankle_tune: ok"
