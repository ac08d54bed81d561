#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The layer rules of the tree (README.md, Layout): which folder may include
# which, no cycle between folders, and no simulator or tool code linked into
# the hardware programs. Fails with the offending file and line.
# Usage: tools/check-layers.sh SOURCE_ROOT BUILD_DIR
#   SOURCE_ROOT  the tree to check (its control/ hal/ firmware/ sim_plant/ tools/)
#   BUILD_DIR    where the link maps of the programs are (PROGRAM.map); a
#                missing map is an error for the hardware programs
set -euo pipefail
root=${1:?source root}
build=${2:?build dir}

# ROOM: the folders a file in ROOM may include from (its own is always allowed).
declare -A allowed=(
    [control]=""
    [hal]=""
    [firmware]="hal control"
    [firmware/host]="firmware hal control"
    [firmware/linux]="firmware/host firmware hal control"
    [firmware/stm32f4]="firmware hal control"
    [sim_plant/analysis]="firmware/host firmware hal control"
    [sim_plant/rng]=""
    [sim_plant/optim]="sim_plant/rng"
    [sim_plant/drives]="firmware/host hal control sim_plant/rng"
    [sim_plant/walker]="sim_plant/analysis firmware/host firmware hal control sim_plant/rng"
    [sim_plant/bench]="sim_plant/walker sim_plant/analysis firmware/host firmware hal control sim_plant/rng"
    [sim_plant/sil]="sim_plant/drives sim_plant/walker sim_plant/bench sim_plant/analysis firmware/host firmware hal control sim_plant/rng"
    [sim_plant/api]="sim_plant/sil sim_plant/drives sim_plant/walker sim_plant/bench sim_plant/analysis firmware/host firmware hal control sim_plant/rng"
    [sim_plant/tune]="sim_plant/optim sim_plant/sil sim_plant/drives sim_plant/walker sim_plant/bench sim_plant/analysis firmware/host firmware hal control sim_plant/rng"
    [tools]="sim_plant/tune sim_plant/sil sim_plant/drives sim_plant/walker sim_plant/bench sim_plant/analysis sim_plant/optim firmware/host firmware hal control sim_plant/rng"
)
# PROGRAM: libraries (build/rel/lib/libNAME.a) it must never contain.
declare -A forbidden_libs=(
    [ankle-fw]="sim"
)
# Object paths a hardware program must never contain.
hardware_forbidden_paths='(^|/)(sim_plant|tools)/'

fail=0
say() { echo "layers: $*" >&2; fail=1; }

# The room of PATH (relative to root) into the variable room: sim_plant/X and
# firmware/X for files in those folders or below, else the top folder. Plain
# parameter expansion: this runs for every include of the tree.
room_of() {
    local d=.
    [[ $1 == */* ]] && d=${1%/*}
    case "$d" in
    sim_plant/* | firmware/*)
        local rest=${d#*/}
        room=${d%%/*}/${rest%%/*}
        ;;
    *) room=${d%%/*} ;;
    esac
}

edges=$(mktemp)
trap 'rm -f "$edges"' EXIT
cd "$root"
mapfile -t files < <(find control hal firmware sim_plant tools -name '*.[ch]' 2>/dev/null | sort)
for f in "${files[@]}"; do
    room_of "$f"
    [ -n "${allowed[$room]+set}" ] ||
        say "$f: folder $room has no layer rule (add it to tools/check-layers.sh and README.md)"
done
# Every include of the tree in one grep (a process per file is slow where forks are).
while IFS=: read -r f line inc; do
    room_of "$f"
    from=$room
    [ -n "${allowed[$from]+set}" ] || continue # said above
    [[ $inc =~ \"([^\"]+)\" ]] && hdr=${BASH_REMATCH[1]}
    case "$hdr" in
    */*) room_of "$hdr" && to=$room ;;
    *) to=$from ;; # a header beside the file
    esac
    [ "$to" = "$from" ] && continue
    echo "$from $to" >>"$edges"
    if [[ " ${allowed[$from]} " != *" $to "* ]]; then
        say "$f:$line includes \"$hdr\": $from -> $to is not allowed" \
            "(from $from: ${allowed[$from]:-nothing else})"
    fi
done < <([ ${#files[@]} -eq 0 ] || grep -nHE '^\s*#\s*include\s*"' "${files[@]}" || true)

# No cycle between folders (tsort reports one; the table above allows none).
if sort -u "$edges" | tsort >/dev/null 2>"$edges.err"; then :; else
    say "an include cycle between folders: $(tr '\n' ' ' <"$edges.err")"
fi
rm -f "$edges.err"
cd - >/dev/null

# Link maps: the hardware programs hold no simulator object.
for prog in "${!forbidden_libs[@]}"; do
    map="$build/$prog.map"
    if [ ! -f "$map" ]; then
        say "$map missing: build $prog first"
        continue
    fi
    for lib in ${forbidden_libs[$prog]}; do
        if grep -q "lib$lib\.a(" "$map"; then
            say "$prog links $(grep -o "lib$lib\.a([^)]*)" "$map" | sort -u | head -n 3 | tr '\n' ' ')"
        fi
    done
    bad=$(grep -oE '[^ ()]+\.o\b' "$map" | grep -E "$hardware_forbidden_paths" | sort -u | head -n 3 || true)
    [ -z "$bad" ] || say "$prog links $(tr '\n' ' ' <<<"$bad")"
done
# The STM32F405 images (make stm32f4), when built: no simulator or tool
# object either (the PIL image's simulation is on the host's side of the link).
mcu_images=0
for map in "$build"/stm32f4/*.elf.map; do
    [ -f "$map" ] || continue
    mcu_images=$((mcu_images + 1))
    bad=$(grep -oE '[^ ()]+\.o\b' "$map" | grep -E "$hardware_forbidden_paths" | sort -u | head -n 3 || true)
    [ -z "$bad" ] || say "$(basename "$map" .map) links $(tr '\n' ' ' <<<"$bad")"
done
[ $fail -eq 0 ] || exit 1
echo "layers: ok ($(sort -u "$edges" 2>/dev/null | wc -l) folder edges, all allowed; ${!forbidden_libs[*]} free of simulator code; $mcu_images STM32F405 images checked)"
