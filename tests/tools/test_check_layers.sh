#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The layer check passes on the tree and fails, naming the edge, on copies
# with one rule broken each: an include upwards (into firmware, into the C
# API), a cycle between two
# simulator rooms, a folder with no rule, and a hardware program whose link
# map holds simulator code.
set -euo pipefail
cd "$(dirname "$0")/../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/build"
printf 'build/rel/lib/libfirmware.a(fw.o)\n' >"$tmp/build/ankle-fw.map"

tree() { # NAME: a fresh copy of the sources
    mkdir -p "$tmp/$1"
    cp -r control hal firmware sim_plant tools "$tmp/$1/"
}
expect_fail() { # NAME MESSAGE_PATTERN
    if tools/check-layers.sh "$tmp/$1" "$tmp/build" 2>"$tmp/$1.err"; then
        fail "$1: the check passed"
    fi
    grep -q -- "$2" "$tmp/$1.err" || fail "$1: $(cat "$tmp/$1.err")"
}

tree ok
tools/check-layers.sh "$tmp/ok" "$tmp/build" >/dev/null || fail "the tree itself fails"

tree up
sed -i '0,/#include "pd.h"/s//#include "pd.h"\n#include "firmware\/fw.h"/' "$tmp/up/control/pd.c"
expect_fail up 'control/pd.c:[0-9]* includes "firmware/fw.h": control -> firmware is not allowed'

tree fwsim
sed -i '0,/#include "firmware\/fw.h"/s//#include "firmware\/fw.h"\n#include "sim_plant\/walker\/walker.h"/' \
    "$tmp/fwsim/firmware/fw.c"
expect_fail fwsim 'firmware -> sim_plant/walker is not allowed'

tree apidown # the C API is above the SIL: nothing below may use it
sed -i '0,/#include "sim_plant\/sil\/sil.h"/s//#include "sim_plant\/sil\/sil.h"\n#include "sim_plant\/api\/ankle_api.h"/' \
    "$tmp/apidown/sim_plant/sil/sil_cli.h"
expect_fail apidown 'sim_plant/sil/sil_cli.h:[0-9]* includes "sim_plant/api/ankle_api.h": sim_plant/sil -> sim_plant/api is not allowed'

tree cycle
echo '#include "sim_plant/walker/walker.h"' >>"$tmp/cycle/sim_plant/analysis/svg.h"
expect_fail cycle 'sim_plant/analysis -> sim_plant/walker is not allowed'

# even if the table allowed that edge, the cycle itself fails
sed 's|^\(    \[sim_plant/analysis\]="\)|\1sim_plant/walker |' tools/check-layers.sh >"$tmp/lenient.sh"
grep -q 'sim_plant/analysis\]="sim_plant/walker' "$tmp/lenient.sh" || fail "could not make the lenient table"
if bash "$tmp/lenient.sh" "$tmp/cycle" "$tmp/build" 2>"$tmp/lenient.err"; then
    fail "a cycle between sim_plant/analysis and sim_plant/walker passed"
fi
grep -q 'an include cycle between folders' "$tmp/lenient.err" || fail "cycle: $(cat "$tmp/lenient.err")"

tree newroom
mkdir -p "$tmp/newroom/sim_plant/extra"
echo 'int extra_x(void);' >"$tmp/newroom/sim_plant/extra/x.h"
expect_fail newroom 'folder sim_plant/extra has no layer rule'

tree link
printf 'build/rel/lib/libsim.a(walker.o)\n' >>"$tmp/build/ankle-fw.map"
expect_fail link 'ankle-fw links libsim.a(walker.o)'
printf 'build/rel/lib/libfirmware.a(fw.o)\nbuild/rel/sim_plant/sil/sil.o\n' >"$tmp/build/ankle-fw.map"
expect_fail link 'ankle-fw links build/rel/sim_plant/sil/sil.o'
rm "$tmp/build/ankle-fw.map"
expect_fail link 'ankle-fw.map missing'
echo "test_check_layers: ok"
