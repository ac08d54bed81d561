#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A manual page from a program's --help, so the two never disagree.
# Usage: tools/help2man.sh PROGRAM_FILE SUMMARY VERSION >NAME.1
#   PROGRAM_FILE  a program that runs here (for a cross build: the host build)
set -euo pipefail
prog=${1:?program} summary=${2:?summary} version=${3:?version}
name=$(basename "$prog")
help=$("$prog" --help)
upper=$(tr '[:lower:]' '[:upper:]' <<<"$name")
printf '.TH %s 1 "" "ankle-ctl %s" "ankle-ctl"\n' "$upper" "$version"
printf '.SH NAME\n%s \\- %s\n' "$name" "$summary"
printf '.SH DESCRIPTION\nThe text of \\fB%s \\-\\-help\\fR:\n.PP\n.nf\n' "$name"
# roff: a backslash is \e; a line starting with . or ' would be a request
sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/" <<<"$help"
printf '.fi\n.SH SEE ALSO\n/usr/share/doc/ankle-ctl/README.md\n'
