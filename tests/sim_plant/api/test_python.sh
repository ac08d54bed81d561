#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Python module ankle_ctl (sim_plant/api/python) over build/libankle.so.1, with
# Debian's pytest under Debian's python3 (python3-cffi, python3-pytest):
# tests/sim_plant/api/test_*.py. Nothing is written into the tree (no bytecode, no
# pytest cache).
set -euo pipefail
cd "$(dirname "$0")/../../.."
[ -f build/libankle.so.1 ] || { echo "FAIL: build/libankle.so.1 missing (run make)" >&2; exit 1; }
export ANKLE_CTL_LIBRARY=$PWD/build/libankle.so.1 PYTHONPATH=$PWD/sim_plant/api/python PYTHONDONTWRITEBYTECODE=1
exec /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/sim_plant/api "$@"
