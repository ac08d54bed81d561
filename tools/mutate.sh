#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Mutation testing of the safety-relevant files: apply each one-line mutant
# of tests/mutation/mutants.txt to a scratch copy of the tree, rebuild the
# unit tests that cover its file, run them, and report the mutants no test
# killed. Not part of make check (about 15 minutes on two cores).
#
# Usage: tools/mutate.sh [MUTANTS_FILE] [FILTER]
#   FILTER  only mutants whose file path contains it
# Exit status: 0 when at least MUTATE_MIN_KILL_PCT (95) % of the
# non-equivalent mutants were killed, 1 otherwise, 2 on a stale mutant (its
# original text is not exactly once in its file).
#
# Mutant lines:  FILE @@ ORIGINAL @@ REPLACEMENT [@@ equivalent: REASON]
# ORIGINAL must occur exactly once in FILE ('\n' in either text is a
# newline); '#' starts a comment line.
set -uo pipefail
cd "$(dirname "$0")/.."
list=$(realpath "${1:-tests/mutation/mutants.txt}")
filter=${2:-}
min_pct=${MUTATE_MIN_KILL_PCT:-95}
work=$(mktemp -d /tmp/ankle-mutate-XXXXXX)
trap 'rm -rf "$work"' EXIT

# The unit tests that cover a file (every test of the folder, and the
# firmware-level ones that drive it through the tick).
tests_for() {
    case "$1" in
    control/*) echo build/tests/control/test_{safety,controller,gait,pd,profile,risefall} \
        build/tests/firmware/test_{fw,fw_sensors,profile_mailbox} ;;
    firmware/fw.c | firmware/device.c) echo build/tests/firmware/test_{fw,fw_sensors,profile_mailbox} \
        build/tests/sim_plant/sil/test_sil ;;
    hal/motor_mit.c | hal/motor.c) echo build/tests/hal/test_motor_mit \
        build/tests/firmware/test_{fw,fw_sensors,profile_mailbox} ;;
    hal/loadcell.c) echo build/tests/hal/test_loadcell build/tests/firmware/test_{fw,fw_sensors} ;;
    hal/motor_cia402.c) echo build/tests/hal/test_motor_cia402 build/tests/firmware/test_fw_sensors ;;
    firmware/stm32f4/bxcan.c) echo build/tests/firmware/stm32f4/test_bxcan ;;
    *) echo "mutate: no test set for $1" >&2; return 1 ;;
    esac
}

echo "mutate: copying the tree to $work"
git ls-files -z | tar --null -cf - -T - | tar -xf - -C "$work"
cd "$work"
echo "mutate: building the tests once"
make -s -j2 $(find tests -name 'test_*.c' -not -path 'tests/fuzz/*' -not -path 'tests/vm/*' |
    sed 's|\.c$||; s|^|build/|') >"$work/build.log" 2>&1 || { tail -n 30 "$work/build.log"; exit 1; }

killed=0 survived=0 equivalent=0 invalid=0 n=0
survivors=()
while IFS= read -r line; do
    case "$line" in '' | '#'*) continue ;; esac
    file=${line%% @@ *}
    rest=${line#* @@ }
    orig=${rest%% @@ *}
    rest=${rest#"$orig"}
    rest=${rest# @@ }
    repl=${rest%% @@ *}
    note=""
    [[ "$rest" == *" @@ "* ]] && note=${rest#* @@ }
    [ -n "$filter" ] && [[ "$file" != *"$filter"* ]] && continue
    n=$((n + 1))
    orig=${orig//\\n/$'\n'}
    repl=${repl//\\n/$'\n'}
    count=$(python3 -c 'import sys; print(open(sys.argv[1]).read().count(sys.argv[2]))' "$file" "$orig")
    if [ "$count" != 1 ]; then
        echo "mutate: stale mutant ($count matches): $line" >&2
        exit 2
    fi
    if [[ "$note" == equivalent:* ]]; then
        equivalent=$((equivalent + 1))
        echo "EQUIVALENT $file: '$orig' -> '$repl' (${note#equivalent: })"
        continue
    fi
    cp "$file" "$work/orig.c"
    python3 -c 'import sys; p,a,b=sys.argv[1:4]; s=open(p).read(); open(p,"w").write(s.replace(a,b,1))' \
        "$file" "$orig" "$repl"
    bins=$(tests_for "$file") || exit 2
    verdict=""
    if ! make -s -j2 $bins >"$work/mut.log" 2>&1; then
        verdict="INVALID"
    else
        for b in $bins; do
            if ! timeout 120 "$b" >"$work/run.log" 2>&1; then
                verdict="KILLED by ${b#build/}"
                break
            fi
        done
    fi
    cp "$work/orig.c" "$file"
    if [ "$verdict" = INVALID ]; then
        invalid=$((invalid + 1))
        echo "INVALID (does not build; fix the mutant): $file: '$orig' -> '$repl'"
    elif [ -n "$verdict" ]; then
        killed=$((killed + 1))
        echo "$verdict: $file: '$orig' -> '$repl'"
    else
        survived=$((survived + 1))
        survivors+=("$file: '$orig' -> '$repl'")
        echo "SURVIVED: $file: '$orig' -> '$repl'"
    fi
done <"$list"

live=$((killed + survived))
pct=$((live > 0 ? 100 * killed / live : 0))
echo
echo "mutate: $n mutants: $killed killed, $survived survived, $equivalent equivalent (listed with" \
    "the reason), $invalid that do not build; $pct % of the non-equivalent killed"
for s in "${survivors[@]}"; do echo "  survivor: $s"; done
[ "$pct" -ge "$min_pct" ]
