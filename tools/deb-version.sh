#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian version of the package from git: tags vX.Y.Z name releases.
#   on a tag v1.2.0                  1.2.0
#   5 commits after it               1.2.0+git5.gabc1234
#   no tag yet (commit 103)          0~git103.gabc1234   (sorts before any release)
#   uncommitted changes              ... .dirty appended
#   a tag v1.3-rc1                   1.3~rc1             (sorts before 1.3)
# Usage: tools/deb-version.sh [DESCRIBE COUNT]
#   DESCRIBE  what `git describe --tags --long --always --dirty --match 'v[0-9]*'`
#             prints; COUNT the commits up to HEAD (git rev-list --count HEAD)
set -euo pipefail
if [ $# -eq 0 ]; then
    desc=$(git describe --tags --long --always --dirty --match 'v[0-9]*')
    count=$(git rev-list --count HEAD)
elif [ $# -eq 2 ]; then
    desc=$1 count=$2
else
    echo "usage: $0 [DESCRIBE COUNT]" >&2
    exit 2
fi
dirty=
case "$desc" in *-dirty) dirty=.dirty desc=${desc%-dirty} ;; esac
if [[ "$desc" =~ ^v([0-9][A-Za-z0-9.~+-]*)-([0-9]+)-g([0-9a-f]+)$ ]]; then
    upstream=${BASH_REMATCH[1]//-/\~}
    n=${BASH_REMATCH[2]} hash=${BASH_REMATCH[3]}
    if [ "$n" -eq 0 ]; then
        v=$upstream${dirty:++dirty}
    else
        v=$upstream+git$n.g$hash$dirty
    fi
elif [[ "$desc" =~ ^[0-9a-f]+$ ]] && [[ "$count" =~ ^[0-9]+$ ]]; then
    v=0~git$count.g$desc$dirty
else
    echo "deb-version: cannot make a version of '$desc' (count '$count')" >&2
    exit 1
fi
# Debian policy 5.6.12, a native package: digits first, then [A-Za-z0-9.+~].
[[ "$v" =~ ^[0-9][A-Za-z0-9.+~]*$ ]] || { echo "deb-version: '$v' is not a Debian version" >&2; exit 1; }
echo "$v"
