#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The purity check passes on control/ and fails on a copy with an OS header
# added or a writable global added.
set -euo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tools/check-purity.sh control "$tmp/ok" >/dev/null

cp -r control "$tmp/stdio"
sed -i '0,/#include "risefall.h"/s//#include "risefall.h"\n#include <stdio.h>/' "$tmp/stdio/risefall.c"
grep -q '<stdio.h>' "$tmp/stdio/risefall.c"
if tools/check-purity.sh "$tmp/stdio" "$tmp/out1" 2>"$tmp/err1"; then
    echo "purity check accepted <stdio.h> in control/" >&2; exit 1
fi
grep -q 'stdio.h' "$tmp/err1"

cp -r control "$tmp/global"
echo 'int ctl_counter_for_test; int ctl_touch(void); int ctl_touch(void) { return ++ctl_counter_for_test; }' >>"$tmp/global/pd.c"
if tools/check-purity.sh "$tmp/global" "$tmp/out2" 2>"$tmp/err2"; then
    echo "purity check accepted a writable global" >&2; exit 1
fi
grep -q 'writable globals' "$tmp/err2"

cp -r control "$tmp/libc"
echo 'extern int puts(const char *); void ctl_say(void); void ctl_say(void) { puts("x"); }' >>"$tmp/libc/pd.c"
if tools/check-purity.sh "$tmp/libc" "$tmp/out3" 2>"$tmp/err3"; then
    echo "purity check accepted a libc call" >&2; exit 1
fi
grep -q 'outside libm' "$tmp/err3"
echo "purity_test: ok"
