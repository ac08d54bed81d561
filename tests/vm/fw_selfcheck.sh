#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the SocketCAN VM (tools/vm/socketcan-vm.sh, -icount): ankle-fw
# selfcheck on vcan0 with the shipped, strict device configuration against
# the drive emulator process: a healthy ankle passes every item; a wrong
# motor ID, an encoder counting against the torque and a loaded load cell
# each fail their own line with exit status 5.
fail() { echo "VMTEST FAIL ankle-fw-selfcheck: $*"; exit 1; }

# check NAME STATUS ITEM VERDICT TEXT -- emulator options
check() {
    name=$1 status=$2 item=$3 verdict=$4 text=$5
    shift 6
    ankle-mitemu --realtime --can vcan0 --duration 8 "$@" >/tmp/sc.emu &
    ankle-fw selfcheck --can vcan0 >/tmp/sc.$name 2>&1
    rc=$?
    kill %1 2>/dev/null
    wait
    cat /tmp/sc.$name
    [ $rc -eq "$status" ] || fail "$name: exit status $rc, expected $status"
    grep -Eq "^selfcheck: $item +$verdict  .*$text" /tmp/sc.$name || fail "$name: no '$item $verdict' line"
    echo "VMTEST PASS ankle-fw-selfcheck-$name"
}

check healthy 0 direction PASS "plantarflexion" -- --joint free
grep -q "^selfcheck: PASS (6 of 6 passed)$" /tmp/sc.healthy || fail "healthy: not 6 of 6"
check wrong_id 5 drive FAIL "no reply from the drive \(MIT ak80-9, motor ID 1" -- --joint free --id 3
check reversed 5 direction FAIL "the encoder counts against the torque" -- --joint free --reversed
check loaded 5 "load cell" FAIL "(299\.[0-9]|300\.[0-9]) N unloaded" -- --joint free --load 300
