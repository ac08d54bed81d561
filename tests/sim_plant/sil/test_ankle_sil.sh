#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ankle-sil from the command line: results that cannot be written are errors
# naming what failed (stdout and every --out file); fault arguments out of
# range are refused naming the argument and its range; a fault is only
# called tolerated if it was applied.
set -euo pipefail
cd "$(dirname "$0")/../../.."
sil=build/ankle-sil
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
bench=(--plant bench --duration 1)

# ---- results that cannot be written ----------------------------------------
for mode in --json ""; do
    # shellcheck disable=SC2086 # $mode is empty or one word
    if $sil "${bench[@]}" $mode >/dev/full 2>"$tmp/err"; then fail "stdout to /dev/full ($mode): exit 0"; fi
    grep -q 'ankle-sil: cannot write standard output' "$tmp/err" ||
        fail "stdout to /dev/full ($mode): $(cat "$tmp/err")"
done

touch "$tmp/file"
if $sil "${bench[@]}" --out "$tmp/file/sub" 2>"$tmp/err"; then fail "--out under a regular file: exit 0"; fi
grep -qF "$tmp/file/sub" "$tmp/err" || fail "--out under a regular file: $(cat "$tmp/err")"

# every file of --out, on a full device or not creatable: the message names it
for f in log.csv can.log report.svg walker.svg walker.csv; do
    for how in full dir; do
        d="$tmp/out-$how-${f%.*}-${f#*.}"
        mkdir -p "$d"
        if [ $how = full ]; then ln -s /dev/full "$d/$f"; else mkdir "$d/$f"; fi
        if $sil --plant walker --duration 1 --out "$d" >/dev/null 2>"$tmp/err"; then
            fail "--out with $f on $how: exit 0"
        fi
        grep -qF "cannot write $d/$f: " "$tmp/err" || fail "--out with $f on $how: $(cat "$tmp/err")"
    done
done

# ---- fault arguments ---------------------------------------------------------
# each refused with exit 2, naming the argument and its allowed range
while read -r spec what; do
    set +e
    $sil "${bench[@]}" --fault "$spec" >/dev/null 2>"$tmp/err"
    rc=$?
    set -e
    [ $rc -eq 2 ] || fail "--fault $spec: exit $rc ($(cat "$tmp/err"))"
    grep -qF -- "$spec" "$tmp/err" && grep -qF -- "$what" "$tmp/err" ||
        fail "--fault $spec: want '$what' in: $(cat "$tmp/err")"
done <<'SPECS'
busoff@1e300+1 T in [0, 36000] s
busoff@0.5+1e300 DUR in [1e-06, 36000] s
busoff@0.5+1e-9 DUR in [1e-06, 36000] s
busoff@0.5+0 DUR in [1e-06, 36000] s
busoff@0.5+nan DUR in [1e-06, 36000] s
driver-silent@1e19 T in [0, 36000] s
driver-silent@-1 T in [0, 36000] s
driver-silent@nan T in [0, 36000] s
angle-nan@inf T in [0, 36000] s
can-drop=1.5 P in (0, 1]
can-drop=nan P in (0, 1]
can-drop=-0.1 P in (0, 1]
can-drop=0 P in (0, 1]
can-delay=2.5 CYCLES a whole number in [1, 50]
can-delay=0 CYCLES a whole number in [1, 50]
can-delay=51 CYCLES a whole number in [1, 50]
driver-silent@1 beyond the run: T in [0, 1) s (--duration 1)
SPECS

# sil_expect WANT ARGS...: ankle-sil's output into $out; its exit status must be WANT
sil_expect() {
    local want=$1 rc=0
    shift
    out=$($sil "$@") || rc=$?
    [ $rc -eq "$want" ] || fail "ankle-sil $*: exit $rc, expected $want: $out"
}

# a fault the run never reached is not applied, and never "tolerated"
out=$($sil --plant bench --strides 1 --fault driver-silent@300)
grep -q 'tolerated' <<<"$out" && fail "a fault never applied reported as tolerated: $out"
grep -q 'driver-silent at 300.000 s: not applied (the run ended at ' <<<"$out" ||
    fail "no 'not applied' for a fault the run never reached: $out"
out=$($sil --plant bench --strides 1 --fault driver-silent@300 --json)
grep -q '"applied": false' <<<"$out" || fail "JSON: applied false: $out"

# one that was applied says when
sil_expect 3 --plant bench --duration 3 --fault busoff@2.5+0.05 --json
grep -q '"fault": "busoff", "t_s": 2.5, "applied": true, "t_applied_s": 2.5, "already_safe": false, "ms": 1.0' <<<"$out" ||
    fail "JSON: busoff applied: $out"
out=$($sil --plant bench --duration 3 --fault angle-spike@2 --json)
grep -q '"fault": "angle-spike", "t_s": 2.0, "applied": true, "t_applied_s": 2\.0[0-9]*, "already_safe": false, "ms": null' <<<"$out" ||
    fail "JSON: angle-spike applied and tolerated: $out"
out=$($sil --plant bench --duration 3 --fault angle-spike@2)
grep -q 'angle-spike at 2.000 s (applied at 2.0[0-9]* s): no safe state (tolerated)' <<<"$out" ||
    fail "summary: angle-spike applied and tolerated: $out"

# the outcome for scripts: the exit status, the word and the reason, and the
# clipping by cause (POW on the walker pushes off against the load lever)
outcome() { python3 -c 'import json, sys; j = json.load(sys.stdin); print(j["outcome"] + "|" + j["outcome_why"])' <<<"$out"; }
sil_expect 0 --duration 6 --json
[[ "$(outcome)" == "walked|6.0 s without a fault or a fall" ]] || fail "walked: $(outcome)"
python3 - "$out" <<'PY' || fail "clipped: $out"
import json, sys
c = json.loads(sys.argv[1])["clipped"]
assert sorted(c) == ["load_lever", "rate_limit", "torque_limit"], c
lever = c["load_lever"]
assert lever["cycles"] > 0 and 0 < lever["fraction"] < 1 and 0 < lever["mean_nm"] <= lever["max_nm"], c
PY
# each leg's tracking per channel, the RMSE over the legs made of them
python3 - "$out" <<'PY' || fail "tracking_rmse: $out"
import json, math, sys
w = json.loads(sys.argv[1])
t = w["tracking_rmse"]
angles, forces = ["hip_deg", "knee_deg", "ankle_deg"], ["vgrf_bw", "apgrf_bw"]
assert sorted(t) == ["intact", "residual"] and all(sorted(t[l]) == sorted(angles + forces) for l in t), t
rms = lambda keys: math.sqrt(sum(t[l][k] ** 2 for l in t for k in keys) / (2 * len(keys)))
assert abs(rms(angles) - w["kinematics_rmse_deg"]) < 0.01 * w["kinematics_rmse_deg"], (rms(angles), w)
assert abs(rms(forces) - w["grf_rmse_bw"]) < 0.01 * w["grf_rmse_bw"], (rms(forces), w)
PY
sil_expect 3 --duration 6 --fault driver-silent@3 --json
[[ "$(outcome)" == "fault|faults latched: stale_driver; final state FAULT"* ]] || fail "fault: $(outcome)"
sil_expect 4 --duration 6 --walker-params sim_plant/walker/params/walker.yaml --json
[[ "$(outcome)" =~ ^fell\|the\ walker\ fell\ at\ [0-9.]+\ s\ with\ no\ fault\ latched$ ]] || fail "fell: $(outcome)"
sil_expect 4 --duration 6 --walker-params sim_plant/walker/params/walker.yaml
grep -q "clipped: load lever [0-9]* cycles" <<<"$out" || fail "summary: no clipping line: $out"
out=$($sil --duration 1 --pil /nonexistent.elf 2>&1) && fail "--pil without an image ran"
echo "test_ankle_sil: ok"
