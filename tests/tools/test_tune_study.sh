#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/tune-study.sh (make tune-study) with a search of one generation: the
# eight conditions in the study's order, the variants from the tuned POW,
# the summary's tables; a second run keeps every finished condition; a
# condition that did not finish runs again alone; a changed tuned POW takes
# every condition that starts from it along (PASS stays); other options run
# everything again; --model H0918 starts POW and PASS from the H0918 sets; an
# unknown model is refused.
set -euo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
out=$tmp/s
conditions="pow pass pow_continued mc ijl rjl irjl dynbal"
study_args=(--population 2)
study() { tools/tune-study.sh "$out" --generations 1 --seeds 1 --rounds 1 "${study_args[@]}" \
    --evaluation 1 --check 1 --no-report --jobs 1 >"$tmp/out" 2>"$tmp/err" || fail "tune-study: $(tail -n 5 "$tmp/err")"; }
ran() { grep '^== ' "$tmp/err" | grep -v 'kept from an earlier run' | sed 's/^== //' | tr '\n' ' '; }
kept() { grep -c 'kept from an earlier run' "$tmp/err" || true; }

study
[ "$(ran)" = "$conditions " ] || fail "first run ran: $(ran)"
[ "$(cut -d' ' -f1 "$out/times.txt" | tr '\n' ' ')" = "$conditions " ] || fail "times: $(cat "$out/times.txt")"
rows=$(awk '/^\| condition \| metabolic/ { t = 1; next } t && /^$/ { exit } t && /^\| [A-Z]/ { n++ } END { print n + 0 }' "$out/summary.md")
[ "$rows" = 8 ] || fail "the conditions' table has $rows rows: $(cat "$out/summary.md")"
grep -q '^| IRJL | knee_residual_bw |' "$out/summary.md" || fail "no IRJL row in the variants' table"
for c in pow_continued mc ijl rjl irjl dynbal; do # each variant's base is the tuned POW pair
    grep -qE "^# Base profile $out/pow/profile.yaml, walker set $out/pow/walker.yaml with feed-forward excitations \(the objective's tune: feedforward\);" "$out/$c/profile.yaml" ||
        fail "$c does not start from the tuned POW: $(sed -n 3p "$out/$c/profile.yaml")"
done
grep -qF "# Base profile profiles/pass.yaml," "$out/pass/profile.yaml" || fail "PASS's base: $(sed -n 3p "$out/pass/profile.yaml")"
grep -q '^| MC | .* | no report | no report | [0-9]* |$' "$out/summary.md" || fail "MC's robustness (--no-report): $(grep '^| MC |' "$out/summary.md")"
cp "$out/summary.md" "$tmp/summary1.md"

study
[ -z "$(ran)" ] && [ "$(kept)" = 8 ] || fail "second run ran '$(ran)', kept $(kept)"
cmp -s "$out/summary.md" "$tmp/summary1.md" || fail "the summary changed with nothing run"
# a report's robustness runs, counted (as ankle-tune writes them)
printf 'pair,push_off_scale,outcome\nbase,0.8,walked\nbase,0.9,walked\nbase,1.1,walked\nbase,1.2,fell\ntuned,0.8,fell\ntuned,0.9,fault\ntuned,1.1,walked\ntuned,1.2,refused\n' \
    >"$out/mc/robustness.csv"
study
grep -q '^| MC | .* | 1/4 (base 3/4) | no report | [0-9]* |$' "$out/summary.md" || fail "MC's robustness: $(grep '^| MC |' "$out/summary.md")"
echo '{"outcome": "walked"}' >"$out/mc/after.json" # a report of before starts.csv existed
study
grep -q '^| MC | .* | walked | 1/4 (base 3/4) | not measured | [0-9]* |$' "$out/summary.md" ||
    fail "MC's starts, not measured: $(grep '^| MC |' "$out/summary.md")"
printf 'pair,init_speed_m_s,outcome\nbase,0.97,walked\nbase,0.99,walked\nbase,1.01,walked\nbase,1.03,walked\ntuned,0.97,fell\ntuned,0.99,walked\ntuned,1.01,fell\ntuned,1.03,fell\n' \
    >"$out/mc/starts.csv"
study
grep -q '^| MC | .* | 1/4 (base 3/4) | 1/4 (base 4/4) | [0-9]* |$' "$out/summary.md" || fail "MC's starts: $(grep '^| MC |' "$out/summary.md")"
for empty in '' 'pair,push_off_scale,outcome\n' 'pair,push_off_scale,outcome\n\n'; do # a report cut short
    printf "$empty" >"$out/pass/robustness.csv"
    study
    grep -q '^| PASS | .* | no runs | no report | [0-9]* |$' "$out/summary.md" ||
        fail "PASS's robustness without rows ('$empty'): $(grep '^| PASS |' "$out/summary.md")"
done
printf 'pair,push_off_scale,outcome\n' >"$out/pass/robustness.csv"
for p in base tuned; do for f in 0.8 0.9 1.1 1.2; do echo "$p,$f,no-push-off"; done; done >>"$out/pass/robustness.csv"
study
grep -q '^| PASS | .* | n/a (no push-off pattern) | no report | [0-9]* |$' "$out/summary.md" || fail "PASS's robustness: $(grep '^| PASS |' "$out/summary.md")"
rm "$out/mc/robustness.csv" "$out/mc/starts.csv" "$out/mc/after.json" "$out/pass/robustness.csv"
# the held-out comparison: each seed's mean over the cases every seed walked (not the base's, not the best's)
h='pair,init_speed_m_s,push_off_scale,outcome,cost,walked,metabolic_j_per_kg_m'
printf '%s\nbase,1.1,1,walked,1,1,1.0\n201,1.1,1,walked,1,1,4.0\n201,1.2,1,walked,1,1,4.2\n201,1,0.95,did-not-walk,1e3,0,1.0\n202,1.1,1,walked,1,1,4.2\n202,1.2,1,walked,1,1,4.4\n202,1,0.95,walked,1,1,1.0\nbest,1.1,1,walked,1,1,1.0\n' "$h" >"$out/mc/validation.csv"
printf '%s\n701,1.1,1,walked,1,1,4.3\n701,1.2,1,walked,1,1,4.5\n702,1.1,1,walked,1,1,4.4\n702,1.2,1,walked,1,1,4.6\n' "$h" >"$out/pow_continued/validation.csv"
study
grep -q '^| MC | metabolic_j_per_kg_m | .* | 4.1000..4.3000 | 4.4000..4.5000 | yes |$' "$out/summary.md" ||
    fail "MC held out: $(grep '^| MC | metabolic' "$out/summary.md")"
sed -i 's/^701,1.1,1,walked,1,1,4.3$/701,1.1,1,walked,1,1,4.1/' "$out/pow_continued/validation.csv"
study
grep -q '^| MC | metabolic_j_per_kg_m | .* | 4.1000..4.3000 | 4.3000..4.5000 | no |$' "$out/summary.md" ||
    fail "MC held out, overlapping: $(grep '^| MC | metabolic' "$out/summary.md")"
rm "$out/mc/validation.csv" "$out/pow_continued/validation.csv"
# the seeds in the objective's first case (cases.csv), not seeds.csv's means over the cases
cp "$out/pow_continued/cases.csv" "$tmp/cases.csv"
printf '%s\nbase,1,1,walked,1,1,9.0\n701,1,1,walked,1,1,4.5\n701,1,0.9,walked,1,1,1.0\n702,1,1,walked,1,1,4.6\n702,1,0.9,walked,1,1,1.0\nbest,1,1,walked,1,1,4.55\nbest,1,0.9,walked,1,1,1.0\n' "$h" \
    >"$out/pow_continued/cases.csv"
study
grep -q '^| MC | metabolic_j_per_kg_m | [^|]* | [^|]* | 4\.550 | 4\.500\.\.4\.600 |' "$out/summary.md" &&
    grep -q '^| POW_CONTINUED | 4\.550 | 4\.500\.\.4\.600 |' "$out/summary.md" ||
    fail "the control in its first case: $(grep '^| MC | metabolic\|^| POW_CONTINUED' "$out/summary.md")"
cp "$tmp/cases.csv" "$out/pow_continued/cases.csv"

sed -i '/^ijl /d' "$out/times.txt" # as if the run had stopped during IJL
study
[ "$(ran)" = "ijl " ] && [ "$(kept)" = 7 ] || fail "ijl unfinished: ran '$(ran)', kept $(kept)"
[ "$(grep -c '' "$out/times.txt")" = 8 ] || fail "times after ijl again: $(cat "$out/times.txt")"

sed -i '2a # tuned again' "$out/pow/profile.yaml" # the variants' base changed
build/ankle-profile sign "$out/pow/profile.yaml" >/dev/null || fail "ankle-profile sign"
study
[ "$(ran)" = "pow_continued mc ijl rjl irjl dynbal " ] && [ "$(kept)" = 2 ] ||
    fail "POW changed: ran '$(ran)', kept $(kept)"

study_args=(--population 3)
study
[ "$(ran)" = "$conditions " ] || fail "other options: ran '$(ran)'"

# the H0918 patient: POW's and PASS's base walker sets, and every condition run again
tools/tune-study.sh --model H0918 "$out" --generations 1 --seeds 1 --rounds 1 "${study_args[@]}" \
    --evaluation 1 --check 1 --no-report --jobs 1 >"$tmp/out" 2>"$tmp/err" || fail "H0918: $(tail -n 5 "$tmp/err")"
[ "$(ran)" = "$conditions " ] || fail "H0918: ran '$(ran)'"
for c in pow pass; do
    grep -qF "walker set sim_plant/walker/params/walker_${c}_h0918.yaml;" "$out/$c/profile.yaml" ||
        fail "H0918 $c's base: $(sed -n 3p "$out/$c/profile.yaml")"
done
grep -q '^model: H0918' "$out/mc/walker.yaml" || fail "MC from the H0918 POW has no H0918 set"
grep -q '^Walker model H0918 ' "$out/summary.md" || fail "the summary does not name H0918: $(head -n 1 "$out/summary.md")"
st=0; tools/tune-study.sh --model H1 "$out" >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 2 ] && grep -q "model 'H1': H0914 or H0918" "$tmp/err" || fail "--model H1: exit $st $(cat "$tmp/err")"
# after OUT it is refused before anything of OUT is touched
cp "$out/times.txt" "$tmp/times.before"
st=0; tools/tune-study.sh "$out" --model H0918 >/dev/null 2>"$tmp/err" || st=$?
[ $st -eq 2 ] && grep -q "model goes before OUT" "$tmp/err" || fail "--model after OUT: exit $st $(cat "$tmp/err")"
cmp -s "$out/times.txt" "$tmp/times.before" || fail "--model after OUT changed times.txt"
# back to H0914 in the same OUT: POW and PASS start from the H0914 sets again, and everything runs
tools/tune-study.sh --model H0914 "$out" --generations 1 --seeds 1 --rounds 1 "${study_args[@]}" \
    --evaluation 1 --check 1 --no-report --jobs 1 >"$tmp/out" 2>"$tmp/err" || fail "H0914: $(tail -n 5 "$tmp/err")"
[ "$(ran)" = "$conditions " ] || fail "H0914 after H0918: ran '$(ran)'"
grep -qF "walker set sim_plant/walker/params/walker_pow.yaml;" "$out/pow/profile.yaml" ||
    fail "H0914 POW's base: $(sed -n 3p "$out/pow/profile.yaml")"
echo "test_tune_study: ok"
