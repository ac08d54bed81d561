#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/study-compare.py on seeds files made up for it: the mean +- SD over
# the seeds, the relative metabolic change, each of issue 13's and issue 14's
# checks both ways, directions called only beyond the spread, and its refusals.
set -euo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
head="round,seed,cost,walked,metabolic_j_per_kg_m,knee_intact_bw,knee_residual_bw,wbam_difference,kinematics_deg,grf_bw,speed_m_s,peak_torque_nm,net_work_j_per_stride,metabolic_net_j_per_kg_m,wbam_first_half,wbam_second_half,tracking_error,pelvis_tilt_deg,metabolic_uchida2016_j_per_kg_m,metabolic_uchida2016_net_j_per_kg_m"
# CONDITION, then per seed: metabolic net knee_i knee_r kin grf w1 w2
write() {
    local c=$1; shift
    mkdir -p "$tmp/$c"
    echo "$head" >"$tmp/$c/seeds.csv"
    local k=1
    while [ $# -gt 0 ]; do
        echo "2,$k,1,1,$1,$3,$4,$(awk -v a="$7" -v b="$8" 'BEGIN{print a-b}'),$5,$6,1.3,110,10,$2,$7,$8,1,5,$(awk -v m="$1" 'BEGIN{print m-0.4}'),$(awk -v m="$2" 'BEGIN{print m-0.2}')" >>"$tmp/$c/seeds.csv"
        shift 8; k=$((k + 1))
    done
    echo "2,best,0.5,1,9,9,9,9,9,9,1.3,110,10,9,9,9,1,5,9,9" >>"$tmp/$c/seeds.csv" # only its peak torque is read
}
#       metabolic net   knee_i knee_r kin  grf   w1    w2
write pass 5.0 3.8 5.0 5.0 4.0 0.05 0.068 0.042   5.2 4.0 5.2 5.1 4.2 0.05 0.068 0.042   5.4 4.2 5.4 5.2 4.4 0.05 0.068 0.042
write pow 4.1 2.9 3.9 5.0 4.5 0.08 0.041 0.022   4.2 3.0 4.0 5.0 4.6 0.09 0.041 0.022   4.3 3.1 4.1 5.1 4.7 0.09 0.041 0.022
write mc 3.6 2.4 3.9 5.0 4.5 0.08 0.041 0.029   3.7 2.5 4.0 5.0 4.6 0.09 0.041 0.029   3.8 2.6 4.1 5.1 4.7 0.09 0.041 0.029
write ijl 4.1 2.9 3.0 5.0 4.5 0.08 0.039 0.028   4.2 3.0 3.1 5.0 4.6 0.09 0.039 0.028   4.3 3.1 3.2 5.1 4.7 0.09 0.039 0.028
write rjl 4.1 2.9 3.9 4.0 4.5 0.08 0.041 0.027   4.2 3.0 4.0 4.1 4.6 0.09 0.041 0.027   4.3 3.1 4.1 4.2 4.7 0.09 0.041 0.027
write irjl 4.1 2.9 3.0 4.0 4.5 0.08 0.040 0.020   4.2 3.0 3.1 4.1 4.6 0.09 0.040 0.020   4.3 3.1 3.2 4.2 4.7 0.09 0.040 0.020
write dynbal 4.1 2.9 3.9 5.0 4.5 0.08 0.040 0.032   4.2 3.0 4.0 5.0 4.6 0.09 0.040 0.032   4.3 3.1 4.1 5.1 4.7 0.09 0.041 0.0335
out=$(python3 tools/study-compare.py "$tmp")
row() { grep "^| $1 |" <<<"$out"; }
# PASS: mean 5.2, SD 0.2; +23.8 % against POW's 4.2; the study's +36.1
row PASS | grep -qF '| PASS | 3 | 5.200 +- 0.200 | +23.8 | +36.0 |' || fail "PASS row: $(row PASS)"
row PASS | grep -qF '| 4.000 +- 0.200 | 4.800 +- 0.200 | 3.800 +- 0.200 |' || fail "PASS's costs without basal and Uchida 2016's: $(row PASS)"
row MC | grep -qF '| 3.700 +- 0.100 | -11.9 | -7.8 |' || fail "MC row: $(row MC)"
check() { grep -F "| $1" <<<"$out" | grep -qF "| $2 | $3 |" || fail "check '$1': $(grep -F "| $1" <<<"$out")"; }
check "POW's metabolic cost at least 12 % below PASS (basal included)" "holds" "19.2 % below"
check "POW's metabolic cost at least 15 % below PASS (without basal)" "holds" "25.0 % below"
check "POW's metabolic cost at least 12 % below PASS (Uchida 2016, basal included)" "holds" "20.8 % below"
check "POW's metabolic cost at least 15 % below PASS (Uchida 2016, without basal)" "holds" "26.3 % below"
check "PASS's intact knee peak at least 1.0 BW above POW's" "holds" "+1.20 BW"
check "POW's kinematics RMSE under 5 deg" "holds" "4.60 deg"
check "POW's GRF RMSE under 0.10 BW" "holds" "0.087 BW"
check "WBAM ranges within 1.5x the study's" "holds" "worst 1.02x (DYNBAL second half)"
# directions: beyond the spread, against it, or not called
dir() { grep -F "| $1 | $2 |" <<<"$out" | grep -qF "| $3 | $4 |" || fail "direction $1 $2: $(grep -F "| $1 | $2 |" <<<"$out")"; }
dir MC metabolic_j_per_kg_m lower yes
dir IJL knee_intact_bw lower yes
dir IRJL knee_residual_bw lower yes
dir IJL metabolic_j_per_kg_m "within the spread" "not called"
dir DYNBAL wbam_difference lower yes
dir DYNBAL metabolic_j_per_kg_m "within the spread" "not called"
grep -qF "| here vs POW (no control run) (seeds' ranges) |" <<<"$out" || fail "no control: not said"
# issue 14's list: each variant's own terms, DynBal's WBAM the lowest, the peaks, the 30 s checks, the times
# (3 seeds against 3 all below: the most extreme of the 20 splits, p = 1/20)
check "MC's metabolic cost below POW's, beyond the spread" "holds" "3.600..3.800 against 4.100..4.300, p 0.050"
check "IJL's intact knee peak below POW's, beyond the spread" "holds" "3.000..3.200 against 3.900..4.100, p 0.050"
check "RJL's residual knee peak below POW's, beyond the spread" "holds" "4.000..4.200 against 5.000..5.100, p 0.050"
check "IRJL's intact and residual knee peaks below POW's, beyond the spread" "holds" \
    "3.000..3.200 against 3.900..4.100, p 0.050; 4.000..4.200 against 5.000..5.100, p 0.050"
grep -qF "| MC | metabolic_j_per_kg_m | lower | lower | yes | 0.050 |" <<<"$out" || fail "MC's p: $(grep -F '| MC |' <<<"$out")"
grep -qF "| DYNBAL | metabolic_j_per_kg_m | higher | within the spread | not called | 0.700 |" <<<"$out" ||
    fail "DynBal's metabolic p (the study's direction, higher): $(grep -F '| DYNBAL | metabolic' <<<"$out")"
cmp -s <(python3 tools/study-compare.py "$tmp" --study sim_plant/analysis/data/study004_results.csv) <(echo "$out") ||
    fail "--study with the default file gives another output"
# a replication's seeds join OUT's: MC's three more overlap POW's, so MC no longer holds (n 6)
rep=$tmp/rep
mkdir -p "$rep/mc"
{ head -n 1 "$tmp/mc/seeds.csv"; sed -n '2,4p' "$tmp/pow/seeds.csv" | sed 's/^2,\([123]\),/2,1\1,/'; } >"$rep/mc/seeds.csv"
out2=$(python3 tools/study-compare.py "$tmp" "$rep")
grep -qF "| MC | 6 | 3.950 +- 0.288 |" <<<"$out2" || fail "pooled MC row: $(grep -F '| MC | 6' <<<"$out2")"
grep -F "MC's metabolic cost below POW's" <<<"$out2" | grep -qF "| does not hold | 3.600..4.300 against 4.100..4.300, p 0.167 |" ||
    fail "pooled MC check: $(grep -F "MC's metabolic" <<<"$out2")"
grep -qF "; seeds also from $rep" <<<"$out2" || fail "the replication is not named"
grep -qF "| $tmp's runs: every tuned profile walks 30 s |" <<<"$out2" || fail "pooled: the runs' rows are not OUT's: $out2"
if python3 tools/study-compare.py "$tmp" "$tmp/no-such" >/dev/null 2>"$tmp/err"; then fail "a replication that is not a folder accepted"; fi
grep -qF "$tmp/no-such: not a folder of conditions" "$tmp/err" || fail "no folder: $(cat "$tmp/err")"
# beyond MAX_SPLITS the splits are sampled: 13 against 13 all below
sampled=$(python3 -c 'import importlib.util as u; s = u.spec_from_file_location("c", "tools/study-compare.py"); m = u.module_from_spec(s); s.loader.exec_module(m)
print(m.p_text([float(i) for i in range(13)], [float(i + 13) for i in range(13)], -1), m.p_text([1.0, 2.0], [3.0, 4.0], +1))')
[ "$sampled" = "0.000 (of 200000 random splits) 1.000" ] || fail "sampled splits: $sampled"
sed -i 's/^2,11,/2,1,/' "$rep/mc/seeds.csv"
if python3 tools/study-compare.py "$tmp" "$rep" >/dev/null 2>"$tmp/err"; then fail "a seed in both OUTs accepted"; fi
grep -qF "$rep/mc: seed 1 is in an earlier OUT too" "$tmp/err" || fail "a seed twice: $(cat "$tmp/err")"
dyn="DynBal's WBAM range difference the smallest of the seven conditions, beyond the spread"
check "$dyn" "holds" "0.0075..0.0080 against the lowest of the others, IJL's 0.0110..0.0110"
peaks="the powered conditions' tuned peak torques (mean per-stride peak) within 104..127 N*m"
check "$peaks" "holds" "110.0..110.0 N*m"
check "every tuned profile walks 30 s" "not measured" "no after.json (--no-report)"
check "each tuning run (7) under 15 minutes" "not measured" "no times.txt"
# one of IRJL's two knees not lower is enough to fail its row
sed -i '2,4s/^\(2,[123],1,1,[0-9.]*,[0-9.]*,\)4\.[012],/\15.2,/' "$tmp/irjl/seeds.csv"
out=$(python3 tools/study-compare.py "$tmp")
check "IRJL's intact and residual knee peaks below POW's, beyond the spread" "does not hold" \
    "3.000..3.200 against 3.900..4.100, p 0.050; 5.200..5.200 against 5.000..5.100, p 1.000"
sed -i 's/^2,best,0.5,1,9,9,9,9,9,9,1.3,110,/2,best,0.5,1,9,9,9,9,9,9,1.3,127.5,/' "$tmp/ijl/seeds.csv"
sed -i '2s/,0\.012,4\.5,/,0.005,4.5,/' "$tmp/mc/seeds.csv" # MC's first seed: a WBAM difference below DynBal's
for c in pass pow mc ijl rjl irjl; do echo '{"outcome": "walked", "sim_s": 30.0}' >"$tmp/$c/after.json"; done
printf 'pow 572\npass 244\nmc 899\nijl 1\nrjl 1\nirjl 1\n\ndynbal 1\nmc 10\n' >"$tmp/times.txt"
out=$(python3 tools/study-compare.py "$tmp")
check "$peaks" "does not hold" "110.0..127.5 N*m (IJL 127.5 outside)"
check "$dyn" "does not hold" "0.0075..0.0080 against the lowest of the others, MC's 0.0050..0.0120"
check "every tuned profile walks 30 s" "not measured" "no after.json for DYNBAL"
check "each tuning run (7) under 15 minutes" "holds" "the longest MC 899 s" # the longer of MC's two
echo '{"outcome": "walked", "sim_s": 30.0}' >"$tmp/dynbal/after.json"
out=$(python3 tools/study-compare.py "$tmp")
check "every tuned profile walks 30 s" "holds" "7 of 7"
echo '{"outcome": "fell", "sim_s": 30.0}' >"$tmp/rjl/after.json"
echo '{"outcome": "walked", "sim_s": 10.0}' >"$tmp/pass/after.json"
printf 'pow 900\n' >>"$tmp/times.txt"
out=$(python3 tools/study-compare.py "$tmp")
check "every tuned profile walks 30 s" "does not hold" "PASS walked after 10 s, RJL fell after 30 s"
check "each tuning run (7) under 15 minutes" "does not hold" "the longest POW 900 s"
sed -i '/^dynbal /d' "$tmp/times.txt"
out=$(python3 tools/study-compare.py "$tmp")
check "each tuning run (7) under 15 minutes" "not measured" "no time for DYNBAL"
printf 'pow 9:32\n' >>"$tmp/times.txt"
if python3 tools/study-compare.py "$tmp" >/dev/null 2>"$tmp/err"; then fail "times.txt 'pow 9:32' accepted"; fi
grep -qF "times.txt:10: not 'CONDITION SECONDS': pow 9:32" "$tmp/err" || fail "times.txt: $(cat "$tmp/err")"
sed -i '$s/.*/pow 1 2/' "$tmp/times.txt"
if python3 tools/study-compare.py "$tmp" >/dev/null 2>"$tmp/err"; then fail "times.txt 'pow 1 2' accepted"; fi
grep -qF "times.txt:10: not 'CONDITION SECONDS': pow 1 2" "$tmp/err" || fail "times.txt: $(cat "$tmp/err")"
rm "$tmp/times.txt" "$tmp"/*/after.json
# a run with cases: each seed in its objective's first case (cases.csv, here 1 J/(kg m) dearer
# than seeds.csv's mean), not in its other cases nor the base's
awk -F, 'NR == 1 { printf "pair,init_speed_m_s,push_off_scale,outcome"; for (i = 3; i <= NF; i++) printf ",%s", $i; print "" }
    NR == 2 { printf "base,1,1,walked"; for (i = 3; i <= NF; i++) printf ",%s", i == 5 ? 99 : $i; print "" }
    NR > 1 { for (c = 1; c <= 2; c++) { printf "%s,1,%s,walked", $2, c == 1 ? 1 : 0.9
                                        for (i = 3; i <= NF; i++) printf ",%s", (i == 5 && c == 1) ? $i + 1 : $i; print "" } }' \
    "$tmp/pow/seeds.csv" >"$tmp/pow/cases.csv"
out=$(python3 tools/study-compare.py "$tmp")
grep -qF "Read from: pass seeds.csv, pow cases.csv, mc seeds.csv," <<<"$out" || fail "the files read: $(head -n 1 <<<"$out")"
check "POW's metabolic cost at least 12 % below PASS (basal included)" "does not hold" "0.0 % below"
rm "$tmp/pow/cases.csv"
out=$(python3 tools/study-compare.py "$tmp")
check "POW's metabolic cost at least 12 % below PASS (basal included)" "holds" "19.2 % below"
# a seeds.csv of an ankle-tune before the Uchida 2016 columns: those not measured, the rest as before
cp "$tmp/pass/seeds.csv" "$tmp/pass.seeds"
cut -d, -f1-18 "$tmp/pass.seeds" >"$tmp/pass/seeds.csv"
out3=$(python3 tools/study-compare.py "$tmp")
grep -qF '| PASS | 3 | 5.200 +- 0.200 | +23.8 | +36.0 | 4.000 +- 0.200 | not measured | not measured |' <<<"$out3" ||
    fail "PASS without the Uchida 2016 columns: $(grep -F '| PASS |' <<<"$out3")"
grep -qF "| POW's metabolic cost at least 12 % below PASS (Uchida 2016, basal included) | not measured |" <<<"$out3" &&
    grep -qF "| POW's metabolic cost at least 12 % below PASS (basal included) | holds | 19.2 % below |" <<<"$out3" ||
    fail "the checks without PASS's Uchida 2016 columns: $(grep -F 'below PASS' <<<"$out3")"
cp "$tmp/pass.seeds" "$tmp/pass/seeds.csv"
# with the control, the variants are judged against it: a control as low as
# MC leaves MC's metabolic change within the spread
write pow_continued 3.6 2.4 3.9 5.0 4.5 0.08 0.041 0.022   3.7 2.5 4.0 5.0 4.6 0.09 0.041 0.022   3.8 2.6 4.1 5.1 4.7 0.09 0.041 0.022
out=$(python3 tools/study-compare.py "$tmp")
grep -qF "| here vs the control (seeds' ranges) |" <<<"$out" || fail "control: not used"
dir MC metabolic_j_per_kg_m "within the spread" "not called"
check "MC's metabolic cost below the control's, beyond the spread" "does not hold" \
    "3.600..3.800 against 3.600..3.800 (POW's 4.100..4.300), p 0.700"
dir IJL knee_intact_bw lower yes
rm -r "$tmp/pow_continued"
out=$(python3 tools/study-compare.py "$tmp")
# the other way: a POW no better than PASS fails the first checks
sed -i 's/^2,\([123]\),1,1,4\.\([123]\),/2,\1,1,1,5.\2,/' "$tmp/pow/seeds.csv"
out=$(python3 tools/study-compare.py "$tmp")
check "POW's metabolic cost at least 12 % below PASS (basal included)" "does not hold" "0.0 % below"
dir MC metabolic_j_per_kg_m lower yes
# DynBal's cost below POW's where the study's is above: p of "higher" is 1, not 1/20
grep -qF "| DYNBAL | metabolic_j_per_kg_m | higher | lower | no | 1.000 |" <<<"$out" ||
    fail "DynBal's p the other way: $(grep -F '| DYNBAL | metabolic' <<<"$out")"
sed -i '/^2,best,/d' "$tmp/rjl/seeds.csv"
if python3 tools/study-compare.py "$tmp" >/dev/null 2>"$tmp/err"; then fail "a seeds.csv without its best row accepted"; fi
grep -q "rjl/seeds.csv: no best row that walked" "$tmp/err" || fail "no best row: $(cat "$tmp/err")"
echo "2,best,0.5,1,9,9,9,9,9,9,1.3,110,10,9,9,9,1,5,9,9" >>"$tmp/rjl/seeds.csv"
# refusals: no best row, a condition missing, a file from an older ankle-tune, no seed that walked
mv "$tmp/rjl" "$tmp/rjl.x"
if python3 tools/study-compare.py "$tmp" 2>"$tmp/err"; then fail "a missing condition accepted"; fi
grep -q "rjl/seeds.csv" "$tmp/err" || fail "missing: $(cat "$tmp/err")"
mv "$tmp/rjl.x" "$tmp/rjl"
cut -d, -f1-13 "$tmp/ijl/seeds.csv" >"$tmp/ijl/x" && mv "$tmp/ijl/x" "$tmp/ijl/seeds.csv"
if python3 tools/study-compare.py "$tmp" 2>"$tmp/err"; then fail "an old seeds.csv accepted"; fi
grep -q "ijl/seeds.csv: no column metabolic_net_j_per_kg_m" "$tmp/err" || fail "old: $(cat "$tmp/err")"
sed -i 's/^2,\([123]\),1,1,/2,\1,1,0,/' "$tmp/mc/seeds.csv"
if python3 tools/study-compare.py "$tmp" 2>"$tmp/err"; then fail "a condition where no seed walked accepted"; fi
grep -q "mc/seeds.csv: no seed walked" "$tmp/err" || fail "none walked: $(cat "$tmp/err")"
echo "test_study_compare: ok"
