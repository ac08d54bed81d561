#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the icount VM (tools/vm/socketcan-vm.sh): the real ankle-fw against
# ankle-mitemu over the unix: link. Guest time does not depend on the host's
# load, so every check is strict (exit 0, no fault, no missed deadline).
#   1. as a normal user without real-time rights it starts, warns and runs;
#   2. SIGTERM: damping, then the drive's exit command as the last frame;
#   3. hot reload: invalid, huge, truncated, FIFO, directory and crafted
#      files are each refused with the reason and the old profile stays;
#      then a valid profile is staged and swapped in.
d=/tmp/fwu
mkdir -p $d && chmod 777 $d
name=setup
fail() { echo "VMTEST FAIL $name: $*"; cat $d/*.err $d/*.out 2>/dev/null | tail -n 20; exit 1; }
pass() { echo "VMTEST PASS $name${1:+ ($1)}"; }

# Wait (guest time) until FILE holds at least N lines matching PATTERN.
wait_for() { # FILE PATTERN N
    i=0
    while [ "$(grep -c -- "$2" "$1" 2>/dev/null)" -lt "$3" ]; do
        i=$((i + 1))
        [ $i -le 100 ] || return 1
        sleep 0.1
    done
}

run_fw() { # TAG PROFILE [USER]: start emulator and firmware, fw pid in $fw
    tag=$1 prof=$2
    emu_cmd="exec ankle-mitemu --can unix:$d/$tag.bus --duration 60 --realtime"
    if [ -n "${3:-}" ]; then
        su -s /bin/sh "$3" -c "$emu_cmd" >$d/$tag.emu 2>&1 &
    else
        sh -c "$emu_cmd" >$d/$tag.emu 2>&1 &
    fi
    emu=$!
    sleep 0.2
    cmd="exec ankle-fw --can unix:$d/$tag.bus --profile $prof --activate --log $d/$tag.log"
    if [ -n "${3:-}" ]; then
        su -s /bin/sh "$3" -c "$cmd" >$d/$tag.out 2>$d/$tag.err & # su execs: $! is ankle-fw
    else
        sh -c "$cmd" >$d/$tag.out 2>$d/$tag.err &
    fi
    fw=$!
}

stop_fw() { # TAG: SIGTERM, wait, status in $rc
    kill -TERM $fw
    wait $fw
    rc=$?
    kill $emu 2>/dev/null
    wait $emu 2>/dev/null
}

# ---- 1. a normal user, no real-time rights ---------------------------------
name=fw-normal-user
cp /data/pow.yaml $d/user.yaml && chmod 644 $d/user.yaml
run_fw user $d/user.yaml nobody
wait_for $d/user.err "STANDBY -> ACTIVE" 1 || fail "never ACTIVE"
sleep 1
stop_fw
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "no SCHED_FIFO" $d/user.err || fail "no warning about the missing real-time rights"
grep -q "faults seen: none" $d/user.out || fail "a fault latched"
pass "$(grep -c ' 001#' $d/user.log) commands as uid $(su nobody -s /bin/sh -c 'id -u')"

# ---- 2. SIGTERM --------------------------------------------------------------
name=fw-sigterm
cp /data/pow.yaml $d/term.yaml
run_fw term $d/term.yaml
wait_for $d/term.err "STANDBY -> ACTIVE" 1 || fail "never ACTIVE"
sleep 1
stop_fw
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "ACTIVE -> STANDBY" $d/term.err || fail "no damping before the stop"
grep -q "STANDBY -> IDLE" $d/term.err || fail "did not stop"
grep -q "deadline misses 0," $d/term.out || fail "deadline misses"
tail -n 1 $d/term.log | grep -q " 001#FFFFFFFFFFFFFFFD$" || fail "the last frame is not the exit command"
pass

# ---- 3. hot reload -------------------------------------------------------------
name=fw-reload
p=$d/reload.yaml
cp /data/pow.yaml $p
run_fw reload $p
wait_for $d/reload.err "STANDBY -> ACTIVE" 1 || fail "never ACTIVE"
refused=0
expect_refused() { # CASE REASON_PATTERN
    kill -HUP $fw
    refused=$((refused + 1))
    wait_for $d/reload.err "reload refused" $refused || fail "$1: no answer to SIGHUP"
    kill -0 $fw 2>/dev/null || fail "$1: ankle-fw died"
    grep "reload refused" $d/reload.err | tail -n 1 | grep -q -- "$2" ||
        fail "$1: refused for another reason: $(grep 'reload refused' $d/reload.err | tail -n 1)"
    echo "VMTEST NOTE reload $1: $(grep 'reload refused' $d/reload.err | tail -n 1)"
}
cp /data/invalid.yaml $d/new && mv $d/new $p
expect_refused invalid "$p:1:1: error: missing required key"
truncate -s 100000000 $d/new && mv $d/new $p
expect_refused huge "too large"
cp /data/truncated_pass.yaml $d/new && mv $d/new $p
expect_refused truncated "$p:"
rm -f $p && mkfifo $p
expect_refused fifo "not a regular file"
rm -f $p && mkdir $p
expect_refused directory "is a directory"
rmdir $p && cp /data/crafted_escapes.yaml $p
expect_refused crafted "$p:.*: error: .*too"
cp /data/pass.yaml $d/new && mv $d/new $p
kill -HUP $fw
wait_for $d/reload.err "staged" 1 || fail "a valid profile was not staged"
wait_for $d/reload.err "profile 'PASS' now active" 1 || fail "the staged profile never became active"
stop_fw
[ $rc -eq 0 ] || fail "exit status $rc"
grep -q "active profile 'PASS', profile swaps 1," $d/reload.out || fail "summary: $(head -n 1 $d/reload.out)"
grep -q "deadline misses 0," $d/reload.out || fail "deadline misses during the reloads"
pass "6 hostile files refused, then PASS swapped in"

# ---- 4. clearing a latched FAULT without a restart (SIGUSR1) -------------------
name=fw-reset
cp /data/pow.yaml $d/reset.yaml
run_fw reset $d/reset.yaml
wait_for $d/reset.err "STANDBY -> ACTIVE" 1 || fail "never ACTIVE"
kill -KILL $emu # the drive goes silent
wait $emu 2>/dev/null
wait_for $d/reset.err "ACTIVE -> FAULT" 1 || fail "a silent drive did not fault"
kill -USR1 $fw
wait_for $d/reset.err "reset (SIGUSR1) refused" 1 || fail "no answer to the reset"
grep "reset (SIGUSR1) refused" $d/reset.err | grep -q stale_driver || fail "refused without naming the cause"
sh -c "exec ankle-mitemu --can unix:$d/reset.bus --duration 60 --realtime" >$d/reset.emu2 2>&1 &
emu=$!
sleep 0.5
grep -q "FAULT -> STANDBY" $d/reset.err && fail "the fault cleared itself without a reset"
kill -USR1 $fw
wait_for $d/reset.err "reset (SIGUSR1) accepted" 1 || fail "the reset was not accepted with the drive back"
wait_for $d/reset.err "STANDBY -> ACTIVE" 2 || fail "not ACTIVE again after the reset"
stop_fw
[ $rc -eq 3 ] || fail "exit status $rc (a fault latched during the run: 3)"
pass "refused while the drive was silent, accepted when it answered"
