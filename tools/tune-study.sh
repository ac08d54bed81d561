#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The study's seven conditions tuned in its order: POW from the shipped POW
# profile and walker set, PASS from the shipped PASS pair, and each variant
# (MC, IJL, RJL, IRJL, DynBal) from the tuned POW, as the study seeded its
# variants from the best POW solution, and the control beside them: POW's own
# objective run from the tuned POW with the variants' search
# (profiles/objectives/pow_continued.yaml). Then a table of every condition's
# tuned measures with the spread over its seeds, and each variant's own term
# against the control's seeds (OUT/summary.md).
# A condition already done in OUT is kept, so a study that was stopped goes
# on where it stopped: done means its line in OUT/times.txt (written when its
# ankle-tune finished) and OUT/C/inputs (the options and the SHA-256 of its
# objective, base profile and walker set) the same as this run's. So other
# options, an edited objective or a POW tuned again (the variants' base) run
# the condition again; a rebuilt ankle-tune does not (delete OUT/C for that).
# --model H0918 starts POW and PASS from the H0918 walker sets (BFSH and RF on
# both legs; sim_plant/walker/params/README.md) instead of H0914's.
# Usage: tools/tune-study.sh [--model H0914|H0918] OUT [ankle-tune options...]   (make tune-study)
set -euo pipefail
usage="usage: tools/tune-study.sh [--model H0914|H0918] OUT [ankle-tune options]"
model=H0914
suffix= # the walker sets' file names: walker_pow$suffix.yaml
if [ "${1:-}" = --model ]; then
    model=${2:-}
    case "$model" in
    H0914) ;;
    H0918) suffix=_h0918 ;;
    *) echo "tune-study: --model '${2:-}': H0914 or H0918" >&2; exit 2 ;;
    esac
    shift 2
fi
out=${1:?$usage}
shift
for a in "$@"; do # ankle-tune would refuse it only after a condition's old results were removed
    [ "$a" != --model ] || { echo "tune-study: --model goes before OUT ($usage)" >&2; exit 2; }
done
cd "$(dirname "$0")/.."
tune=build/ankle-tune
params=sim_plant/walker/params
mkdir -p "$out"
times="$out/times.txt"
touch "$times"
inputs() { # CONDITION PROFILE WALKER -> what its result depends on
    printf 'options:'
    printf ' %q' "${extra[@]}"
    printf '\n'
    sha256sum "profiles/objectives/$1.yaml" "$2" "$3"
}
one() { # CONDITION PROFILE WALKER
    local t0=$SECONDS now
    now=$(inputs "$@")
    if grep -q "^$1 " "$times" && [ "$(cat "$out/$1/inputs" 2>/dev/null)" = "$now" ]; then
        echo "== $1: kept from an earlier run ($out/$1)" >&2
        return
    fi
    sed -i "/^$1 /d" "$times"
    rm -f "$out/$1/inputs" "$out/$1/after.json" "$out/$1/robustness.csv" "$out/$1/starts.csv" # (a --no-report run writes none)
    rm -f "$out/$1/validation.csv" "$out/$1/cases.csv"
    echo "== $1" >&2
    $tune "profiles/objectives/$1.yaml" --profile "$2" --walker "$3" -o "$out/$1" "${extra[@]}" \
        >"$out/$1.log"
    printf '%s\n' "$now" >"$out/$1/inputs"
    echo "$1 $((SECONDS - t0))" >>"$times"
    tail -n 1 "$out/$1.log" >&2
}
extra=("$@")
one pow profiles/pow.yaml "$params/walker_pow$suffix.yaml"
one pass profiles/pass.yaml "$params/walker_pass$suffix.yaml"
for c in pow_continued mc ijl rjl irjl dynbal; do
    one "$c" "$out/pow/profile.yaml" "$out/pow/walker.yaml"
done

# the table: the tuned point (the "best" row) and the range of the seeds'
# own bests in the last round, each in its objective's first case (cases.csv:
# POW's nominal case, its measures, whether it walked and its peak torque;
# seeds.csv has them over POW's three push-off cases); the outcome of the
# 30 s check run of the tuned pair (after.json); how many of its push-off-scaled runs walked
# (robustness.csv, beside the base pair's), and of its runs from other
# starts (starts.csv)
# (each awk finds its column by the header's name: `k` below)
HEADER='FNR == 1 { k = 0; for (i = 1; i <= NF; i++) if ($i == name) k = i; if (!k) exit 1; next }'
range() { # SEEDS_CSV COLUMN -> "min..max"
    awk -F, -v name="$2" "$HEADER"'
        $2 != "best" && $4 == 1 { v = $k + 0; if (n++ == 0 || v < lo) lo = v; if (n == 1 || v > hi) hi = v }
        END { if (n) printf "%.3f..%.3f", lo, hi; else printf "no seed walked" }' "$1"
}
best() { # SEEDS_CSV COLUMN -> the best row's value
    awk -F, -v name="$2" "$HEADER"' $2 == "best" { printf "%.3f", $k }' "$1"
}
below_all() { # VARIANT_CSV CONTROL_CSV COLUMN -> yes when every seed of the first is below every seed of the second
    awk -F, -v name="$3" "$HEADER"'
        FNR == 2 { f++ } f == 1 && $2 != "best" && $4 == 1 { if (!n1++ || $k > hi) hi = $k }
        f == 2 && $2 != "best" && $4 == 1 { if (!n2++ || $k < lo) lo = $k }
        END { print (n1 && n2 && hi < lo) ? "yes" : "no" }' "$1" "$2"
}
held() { # VARIANT_VALIDATION CONTROL_VALIDATION COLUMN -> "v|k SEED MEAN": each seed's mean over
    # the held-out cases every seed of both walked (a seed that fell in a hard case is not
    # scored on the easy ones alone); the base and the run's best (a seed's pair again) left out
    awk -F, -v name="$3" "$HEADER"'
        $1 != "base" && $1 != "best" {
            p = (FNR == NR ? "v " : "k ") $1; c = $2 "," $3
            pairs[p] = 1; cases[c] = 1; val[p, c] = $k; ok[p, c] = $4 == "walked" }
        END { for (c in cases) { all = 1; for (p in pairs) if (!ok[p, c]) all = 0; if (all) common[c] = 1 }
              for (p in pairs) { s = 0; n = 0; for (c in common) { s += val[p, c]; n++ }
                                 if (n) printf "%s %.4f\n", p, s / n } }' "$1" "$2"
}
held_range() { # VARIANT_VALIDATION CONTROL_VALIDATION COLUMN v|k -> "min..max" of that side's held-out means
    [ -f "$1" ] && [ -f "$2" ] || { printf 'no validation'; return; }
    held "$1" "$2" "$3" | awk -v w="$4" '$1 == w { v = $3 + 0; if (n++ == 0 || v < lo) lo = v; if (n == 1 || v > hi) hi = v }
        END { if (n) printf "%.4f..%.4f", lo, hi; else printf "no case every seed walked" }'
}
held_below() { # VARIANT_VALIDATION CONTROL_VALIDATION COLUMN -> yes when every held-out mean of the variant is below every one of the control
    [ -f "$1" ] && [ -f "$2" ] || { printf 'no validation'; return; }
    held "$1" "$2" "$3" | awk '$1 == "v" { if (!n1++ || $3 > hi) hi = $3 } $1 == "k" { if (!n2++ || $3 < lo) lo = $3 }
        END { print (n1 && n2 && hi < lo) ? "yes" : "no" }'
}
robust() { # ROBUSTNESS_CSV|STARTS_CSV -> "tuned walked/runs (base walked/runs)"; runs: those that ran or were refused
    # ("no runs" for a file without rows: a report cut short)
    [ -f "$1" ] || { [ -f "$(dirname "$1")/after.json" ] && printf 'not measured' || printf 'no report'; return; }
    awk -F, 'NR > 1 && NF { rows++ } NR > 1 && $3 != "no-push-off" { n[$1]++; w[$1] += $3 == "walked" }
        END { if (!rows) printf "no runs"
              else if (!n["tuned"] && !n["base"]) printf "n/a (no push-off pattern)"
              else printf "%d/%d (base %d/%d)", w["tuned"], n["tuned"], w["base"], n["base"] }' "$1"
}
tables=$(mktemp -d)
trap 'rm -rf "$tables"' EXIT
first_case() { # CONDITION -> a file of seeds.csv's columns: the seeds' bests and the run's best in
    # the objective's first case (each pair's first row in cases.csv), or seeds.csv without cases.csv
    local c="$out/$1/cases.csv"
    [ -f "$c" ] || { printf '%s' "$out/$1/seeds.csv"; return; }
    awk -F, 'NR == 1 { printf "round,seed"; for (i = 5; i <= NF; i++) printf ",%s", $i; print ""; next }
        $1 == "base" || seen[$1]++ { next }
        { printf "-,%s", $1; for (i = 5; i <= NF; i++) printf ",%s", $i; print "" }' "$c" >"$tables/$1.csv" ||
        { echo "tune-study: cannot read $c" >&2; exit 1; }
    printf '%s' "$tables/$1.csv"
}
json() { # FILE KEY -> value
    python3 -c 'import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print(v if not isinstance(v,float) else f"{v:.3f}")' "$1" "$2"
}
{
    echo "Walker model $model (POW's and PASS's base sets: walker_pow$suffix.yaml, walker_pass$suffix.yaml)."
    echo
    echo "| condition | metabolic J/(kg m) | seeds | intact knee BW | seeds | residual knee BW | seeds | WBAM diff | seeds | peak torque N*m | 30 s check | push-off x0.8..1.2 walked | starts 0.97..1.03 m/s walked | wall s |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    for c in pass pow pow_continued mc ijl rjl irjl dynbal; do
        s=$(first_case "$c")
        printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "${c^^}" \
            "$(best "$s" metabolic_j_per_kg_m)" "$(range "$s" metabolic_j_per_kg_m)" \
            "$(best "$s" knee_intact_bw)" "$(range "$s" knee_intact_bw)" \
            "$(best "$s" knee_residual_bw)" "$(range "$s" knee_residual_bw)" \
            "$(best "$s" wbam_difference)" "$(range "$s" wbam_difference)" \
            "$(best "$s" peak_torque_nm)" "$(json "$out/$c/after.json" outcome)" \
            "$(robust "$out/$c/robustness.csv")" "$(robust "$out/$c/starts.csv")" \
            "$(awk -v c="$c" '$1 == c { print $2 }' "$times")"
    done
    echo
    echo "Each variant's own term against the control's (POW continued from the tuned POW"
    echo "with the variants' search): lower beyond the spread when every seed's best of the"
    echo "variant is below every seed's best of the control. POW's own seeds for reference."
    echo "Held out: the same for each seed's mean over the validation cases (validation.csv:"
    echo "starts and push-offs the search did not see) that every seed of both walked, where"
    echo "a change that fits only the trajectories it was tuned on does not last."
    echo
    echo "| condition | term | tuned | seeds | control | control's seeds | lower beyond the spread | POW's seeds | held out: seeds | control's | lower beyond the spread |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    for ct in mc:metabolic_j_per_kg_m ijl:knee_intact_bw rjl:knee_residual_bw \
        irjl:knee_intact_bw irjl:knee_residual_bw dynbal:wbam_difference; do
        c=${ct%%:*} t=${ct#*:}
        v=$(first_case "$c") # (one assignment each: a file that cannot be read stops the study)
        k=$(first_case pow_continued)
        p=$(first_case pow)
        vv="$out/$c/validation.csv" kv="$out/pow_continued/validation.csv"
        printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "${c^^}" "$t" "$(best "$v" "$t")" \
            "$(range "$v" "$t")" "$(best "$k" "$t")" "$(range "$k" "$t")" \
            "$(below_all "$v" "$k" "$t")" "$(range "$p" "$t")" \
            "$(held_range "$vv" "$kv" "$t" v)" "$(held_range "$vv" "$kv" "$t" k)" "$(held_below "$vv" "$kv" "$t")"
    done
    echo
    tools/study-compare.py "$out" 2>&1 || echo "(tools/study-compare.py did not finish: its message is above)"
} >"$out/summary.md"
cat "$out/summary.md"
