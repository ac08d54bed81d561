#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Inside the systemd VM (tools/vm/systemd-vm.sh, from tests/vm/test_package.sh):
# the Debian package on a Debian 12 system that boots systemd, with the MIT
# drive emulator on vcan0 as the drive (a foot in the air, --joint free: what
# the self-check asks for). In order:
#   install (nothing starts), systemd-analyze verify, the self-check gate,
#   ankle-can@vcan0 on a vcan, the bench (selfcheck --tare, zero, monitor),
#   start (STANDBY, telemetry grows, SCHED_FIFO), a new profile replaced
#   atomically and reloaded (SIGHUP), ACTIVE after a restart, stop (exit
#   command last, ankle-report reads the telemetry), a crash restarts, SIGUSR1
#   clears a latched fault, no drive: refused by the self-check and no loop,
#   a reinstall keeps edited configuration and the running firmware,
#   remove stops it, purge removes everything.
# Guest time follows the instruction count: waits are bounded (in guest
# seconds) only to end a broken run; no check depends on how long a step took.
# Stops at the first failure, with the journal of the units.
cd /root/vmtest || exit 1
name=setup
fw=ankle-fw@vcan0.service
can=ankle-can@vcan0.service
drive=ankle-drive.service
logs=/var/log/ankle-ctl
exit_frame=' 001#FFFFFFFFFFFFFFFD$'

# each step's guest seconds, to see where a run's time goes
step() { name=$1 t0=$(cut -d' ' -f1 /proc/uptime); }
pass() {
    echo "VMTEST PASS $name${1:+ ($1)} [$(awk -v t0="$t0" '{ printf "%.1f", $1 - t0 }' /proc/uptime) s]"
}
fail() {
    echo "VMTEST FAIL $name: $*"
    systemctl --no-pager status "$fw" "$can" "$drive" 2>&1 | tail -n 40
    journalctl --no-pager -o short-monotonic -u "$fw" -u "$can" -u "$drive" | tail -n 40
    exit 1
}
prop() { systemctl show --property="$2" --value "$1"; } # UNIT PROPERTY
# The messages of a unit's current run. For the firmware, the run and main
# process remembered at its start (an inactive unit is unloaded and forgets
# both): fw_log its messages (not the self-check's), sd_log systemd's about it.
run_log() { journalctl --no-pager -q -o cat _SYSTEMD_INVOCATION_ID="$(prop "$1" InvocationID)"; }
in_run_log() { run_log "$1" | grep -q -- "$2"; } # UNIT PATTERN
remember_run() { inv=$(prop "$fw" InvocationID) mpid=$(prop "$fw" MainPID); }
fw_log() { journalctl --no-pager -q -o cat _SYSTEMD_INVOCATION_ID="$inv" _PID="$mpid"; }
in_fw_log() { fw_log | grep -q -- "$1"; } # PATTERN
sd_log() { journalctl --no-pager -q -o cat INVOCATION_ID="$inv"; }
in_sd_log() { sd_log | grep -q -- "$1"; } # PATTERN
# until the command succeeds, for up to $1 guest seconds (a poll every 0.25 s:
# each journalctl takes CPU from the firmware's 1 kHz loop on the one vCPU)
wait_for() {
    n=$(($1 * 4))
    shift
    until "$@" >/dev/null 2>&1; do
        n=$((n - 1))
        [ $n -gt 0 ] || return 1
        sleep 0.25
    done
}
is_state() { [ "$(prop "$1" ActiveState)" = "$2" ]; } # UNIT STATE
start_drive() {
    systemctl reset-failed "$drive" 2>/dev/null
    systemd-run --quiet --unit=ankle-drive "$(command -v ankle-mitemu)" --can vcan0 --realtime --joint free ||
        fail "cannot start the drive emulator"
    wait_for 10 is_state "$drive" active || fail "the drive emulator is not running"
    drive_inv=$(prop "$drive" InvocationID)
}
# the summary line of the drive emulator's latest run, once it is in the journal
drive_summary() { journalctl --no-pager -q -o cat _SYSTEMD_INVOCATION_ID="$drive_inv" | grep 'page faults while serving'; }
stop_drive() {
    systemctl stop "$drive" 2>/dev/null
    systemctl reset-failed "$drive" 2>/dev/null
    wait_for 20 sh -c "! systemctl -q is-active $drive" || fail "the drive emulator still runs"
}
newest() { ls -t "$logs"/"$1"-vcan0-* 2>/dev/null | head -n 1; } # telemetry | frames
start_fw() { # a manual start: a fresh start-limit count
    systemctl reset-failed "$fw" 2>/dev/null
    systemctl start "$fw" || fail "systemctl start $fw failed: $(prop "$fw" Result); its last messages: $(
        journalctl --no-pager -q -o cat -u "$fw" -n 12 | tr '\n' '|')"
    is_state "$fw" active || fail "not active after the start: $(prop "$fw" ActiveState)"
    remember_run
    wait_for 20 in_fw_log "CALIBRATE -> STANDBY" || fail "never reached STANDBY"
}

# ---- vcan0 ------------------------------------------------------------------------
step vcan
for m in can can-raw can-dev vcan; do modprobe "$m" || fail "modprobe $m"; done
ip link add dev vcan0 type vcan || fail "cannot create vcan0"
wait_for 20 is_state sys-subsystem-net-devices-vcan0.device active ||
    fail "udev gave no device unit for vcan0"
pass "modules can can-raw can-dev vcan; vcan0 created, down"

# ---- install ------------------------------------------------------------------------
step install
deb=$(ls ./ankle-ctl_*_amd64.deb)
dpkg -i "$deb" >dpkg-i.out 2>&1 || { cat dpkg-i.out; fail "dpkg -i exit $?"; }
dpkg-query -W -f='${Status}' ankle-ctl | grep -q 'install ok installed' || fail "not installed"
for f in /usr/bin/ankle-fw /usr/bin/ankle-profile /usr/bin/ankle-candecode /usr/bin/ankle-mitemu /usr/bin/ankle-report; do
    [ -x $f ] || fail "$f missing"
done
ankle-fw --version >/dev/null || fail "ankle-fw does not run (libraries?)"
n=$(dpkg-query -W -f='${Conffiles}\n' ankle-ctl | grep -c '^ /etc/ankle-ctl/')
[ "$n" -eq 4 ] || fail "$n conffiles under /etc/ankle-ctl, expected 4"
cmp -s /etc/ankle-ctl/profile.yaml /usr/share/ankle-ctl/profiles/pow.yaml || fail "profile.yaml is not pow.yaml"
ankle-fw config check /etc/ankle-ctl/device.yaml >/dev/null || fail "the installed device.yaml does not check"
[ "$(stat -c %a $logs)" = 750 ] || fail "$logs missing or not 0750"
grep -q '^ANKLE_FW_ACTIVATE=no$' /etc/ankle-ctl/ankle-fw.env || fail "ACTIVATE is not off as shipped"
systemctl enable "$fw" 2>/dev/null || fail "systemctl enable $fw failed"
active=$(systemctl list-units --no-legend --plain 'ankle-*' | wc -l)
[ "$active" -eq 0 ] || fail "the install started units: $(systemctl list-units --no-legend --plain 'ankle-*')"
dpkg -L ankle-ctl | sort >installed.list
pass "$(wc -l <installed.list) paths, 4 conffiles, nothing started (also once enabled)"

# ---- systemd-analyze verify ---------------------------------------------------------
step verify
systemd-analyze verify "$can" "$fw" >verify.out 2>&1 || { cat verify.out; fail "exit $?"; }
[ ! -s verify.out ] || { cat verify.out; fail "systemd-analyze verify warned"; }
pass "systemd-analyze verify $can $fw: no output"

# ---- the self-check gate, with the real command ---------------------------------------
step selfcheck-gate
ankle-fw selfcheck --config /etc/ankle-ctl/device.yaml --can vcan0 >selfcheck.out 2>&1
src=$?
systemctl start "$fw" 2>/dev/null && fail "started with the self-check failing (exit $src)"
is_state "$fw" active && fail "active without a passing self-check"
[ "$(prop "$fw" ExecMainPID)" = 0 ] || fail "the firmware ran (ExecMainPID $(prop "$fw" ExecMainPID))"
[ -z "$(newest telemetry)" ] || fail "a telemetry file exists: the firmware ran"
sleep 2 # RestartSec is 0.5 s: a restart would have begun
[ "$(prop "$fw" NRestarts)" = 0 ] && is_state "$fw" failed ||
    fail "restarted after a failed self-check: $(prop "$fw" ActiveState), NRestarts $(prop "$fw" NRestarts)"
[ "$src" = 5 ] || fail "ankle-fw selfcheck without a drive: exit $src, expected 5: $(cat selfcheck.out)"
grep -q "FAIL.*drive" selfcheck.out || fail "no drive line in: $(cat selfcheck.out)"
pass "ankle-fw selfcheck exit $src ($(grep -m1 FAIL selfcheck.out)): the unit failed in ExecStartPre, the firmware never ran, no restart"

# ---- ankle-can@vcan0 ------------------------------------------------------------------
step ankle-can
is_state "$can" active || fail "ankle-can@vcan0 was not started with the firmware: $(prop "$can" ActiveState)"
ip link show vcan0 | grep -q 'state UNKNOWN\|,UP' || fail "vcan0 is not up: $(ip link show vcan0)"
ip link show vcan0 | grep -q 'qlen 1000' || fail "txqueuelen: $(ip link show vcan0)"
in_run_log "$can" "without bit timing" || fail "no note on the missing bit timing: $(run_log "$can")"
pass "$(run_log "$can" | tail -n 1)"

# ---- ankle-can@can0 on a real controller (QEMU's SJA1000 card): bit timing ----------------------
step ankle-can-real
c0=ankle-can@can0.service
wait_for 20 is_state sys-subsystem-net-devices-can0.device active || fail "no can0 (QEMU's kvaser_pci)"
systemctl start "$c0" || fail "start: $(run_log "$c0")"
d=$(ip -details link show can0)
for w in ',UP' 'qlen 1000' 'state ERROR-ACTIVE' 'restart-ms 100 ' 'bitrate 1000000 '; do
    printf '%s\n' "$d" | grep -q -- "$w" || fail "no '$w' in: $d"
done
printf 'CAN_BITRATE=500000\nCAN_OPTIONS="sample-point 0.75"\n' >/etc/ankle-ctl/can-can0.env
systemctl restart "$c0" || fail "restart with can-can0.env: $(run_log "$c0")"
d=$(ip -details link show can0)
printf '%s\n' "$d" | grep -q "bitrate 500000 sample-point 0.750" || fail "can-can0.env not applied (the default at 500 kbit/s is 0.875): $d"
systemctl stop "$c0"
ip link show can0 | grep -q 'state DOWN' || fail "can0 not down after the stop: $(ip link show can0)"
printf 'CAN_BITRATE=1M\n' >/etc/ankle-ctl/can-can0.env
systemctl start "$c0" 2>/dev/null && fail "started with CAN_BITRATE=1M"
in_run_log "$c0" "CAN_BITRATE must be a whole number, got '1M'" || fail "no reason given: $(run_log "$c0")"
ip link show can0 | grep -q 'state DOWN' || fail "can0 up after a refused configuration"
rm /etc/ankle-ctl/can-can0.env
systemctl reset-failed "$c0"
pass "can0 at 1 Mbit/s, restart-ms 100, qlen 1000, ERROR-ACTIVE; can-can0.env 500 kbit/s, sample point 0.750 (default 0.875); CAN_BITRATE=1M refused"

# ---- on the bench, as the README's step 5: self-check with tare, zero, monitor ------------
step bench
dev=/etc/ankle-ctl/device.yaml
start_drive
ankle-fw selfcheck --config $dev --can vcan0 --tare >tare.out 2>&1 || fail "selfcheck --tare: exit $?: $(cat tare.out)"
grep -q '^selfcheck: PASS (6 of 6 passed)$' tare.out || fail "selfcheck --tare: $(cat tare.out)"
ankle-fw config check $dev >/dev/null || fail "the tared $dev does not check"
ankle-fw zero --config $dev --can vcan0 >zero.out 2>&1 || fail "zero: exit $?: $(cat zero.out)"
ankle-fw monitor --config $dev --can vcan0 --duration 5 >monitor.out 2>&1 || fail "monitor: exit $?: $(cat monitor.out)"
lines=$(grep -c '^monitor: [0-9]' monitor.out)
[ "$lines" -ge 20 ] || fail "monitor: $lines lines in 5 s: $(cat monitor.out)"
stop_drive
offset=$(sed -n 's/^selfcheck: tare: loadcell.offset_counts \(-\?[0-9]*\) .*/\1/p' tare.out)
after=$(sed -n 's/^zero: after: joint angle \([-+0-9.]*\) deg.*/\1/p' zero.out)
pass "$(grep -c ' PASS  ' tare.out) items passed, tare offset $offset counts; zero: $after deg after; monitor $lines lines"

# ---- start: STANDBY, telemetry, real time ------------------------------------------------
step start
start_drive
start_fw
pid=$mpid
[ "$(cat /proc/"$pid"/comm)" = ankle-fw ] || fail "the main process is $(cat /proc/"$pid"/comm)"
tr '\0' ' ' </proc/"$pid"/cmdline | grep -q -- '--activate' && fail "--activate with ACTIVATE=no"
tel=$(newest telemetry)
frames=$(newest frames)
[ -n "$tel" ] && [ -n "$frames" ] || fail "no telemetry or frame log in $logs: $(ls $logs)"
s1=$(stat -c %s "$tel")
wait_for 20 sh -c "[ \$(stat -c %s $tel) -gt $s1 ]" || fail "the telemetry file does not grow"
s2=$(stat -c %s "$tel")
in_fw_log "STANDBY -> ACTIVE" && fail "went ACTIVE with ANKLE_FW_ACTIVATE=no"
fw_log | grep -q "no SCHED_FIFO\|mlockall\|memory unlocked" && fail "real-time rights: $(fw_log | grep -i 'warning')"
fifo=$(for t in /proc/"$pid"/task/*; do awk '{print $(NF-11), $(NF-12)}' "$t"/stat; done | grep -c '^1 80$')
[ "$fifo" -eq 1 ] || fail "$fifo threads at SCHED_FIFO 80, expected the tick thread"
pass "pid $pid in STANDBY, $(basename "$tel") $s1 -> $s2 bytes, tick thread SCHED_FIFO 80"

# ---- reload: SIGHUP -----------------------------------------------------------------------
# the README's step 8: a new profile, replaced atomically
step reload
new=/usr/share/ankle-ctl/profiles/mc.yaml
ankle-profile check $new >/dev/null || fail "ankle-profile check $new"
tmp=$(mktemp /etc/ankle-ctl/.profile.XXXXXX)
cp $new "$tmp" && sync "$tmp"
mv -f "$tmp" /etc/ankle-ctl/profile.yaml && sync /etc/ankle-ctl
systemctl reload "$fw" || fail "systemctl reload failed"
wait_for 20 in_fw_log "staged" || fail "no reload in the journal"
wait_for 20 in_fw_log "profile 'MC' now active (swap 1)" || fail "the new profile never became active"
[ "$(prop "$fw" MainPID)" = "$pid" ] && is_state "$fw" active || fail "the reload restarted or ended it"
pass "$(fw_log | grep staged | head -n 1)"

# ---- the first walk, as the README's step 6: ACTIVE after a restart -------------------------
step activate
echo ANKLE_FW_ACTIVATE=yes >/etc/ankle-ctl/ankle-fw-vcan0.env
systemctl restart "$fw" || fail "systemctl restart with ACTIVATE=yes: $(prop "$fw" Result)"
remember_run
pid=$mpid
wait_for 20 in_fw_log "STANDBY -> ACTIVE" || fail "not ACTIVE with ANKLE_FW_ACTIVATE=yes"
tr '\0' ' ' </proc/"$pid"/cmdline | grep -q -- '--activate' || fail "no --activate with ACTIVATE=yes"
rm /etc/ankle-ctl/ankle-fw-vcan0.env
tel=$(newest telemetry)
frames=$(newest frames)
pass "pid $pid ACTIVE after a restart with the self-check"

# ---- stop: damping, the drive's exit command ---------------------------------------------
step stop
systemctl stop "$fw" || fail "systemctl stop failed"
is_state "$fw" inactive || fail "after the stop: $(prop "$fw" ActiveState) ($(prop "$fw" Result))"
wait_for 20 in_sd_log "Deactivated successfully" || fail "not a clean end: $(sd_log | tail -n 3)"
in_sd_log "Killing\|timed out\|Main process exited" && fail "not a clean end: $(sd_log | tail -n 3)"
wait_for 20 in_fw_log "cycles at 1000 Hz, final state" || fail "no summary: the firmware did not end by itself"
in_fw_log "faults seen: none" || fail "a fault: $(fw_log | grep 'faults seen')"
in_fw_log "active profile 'MC'" || fail "the restart did not run the new profile: $(fw_log | grep 'active profile')"
tail -n 1 "$frames" | grep -q "$exit_frame" || fail "the last frame is not the exit command: $(tail -n 1 "$frames")"
# reading the trial afterwards, as the README says
ankle-report "$tel" --label trial -o trial.svg --html trial.html >report.out 2>&1 ||
    fail "ankle-report on $tel: $(cat report.out)"
rows=$(($(wc -l <"$tel") - 2))
grep -q "trial: ankle-fw, .*, $rows rows," trial.svg || fail "the report does not hold the $rows rows of $tel"
misses=$(fw_log | sed -n 's/.*deadline misses \([0-9]*\),.*/\1/p')
wait_for 20 sh -c "! systemctl -q is-active $drive" || fail "the drive emulator still hears frames"
# the emulator stands in for a drive's own controller: its memory is locked
# (--realtime), so no reply of its waits for a page
wait_for 20 drive_summary || fail "no summary from the drive emulator"
faults=$(drive_summary | sed -n 's/.*, \([0-9]*\) page faults while serving .*/\1/p')
[ "$faults" = 0 ] || fail "the drive emulator took page faults while it served: $(drive_summary)"
pass "exit 0, last frame $(tail -n 1 "$frames" | awk '{print $3}'), $(wc -l <"$frames") frames logged, $misses deadline misses; ankle-report read its $rows telemetry rows; no page fault in the drive emulator"

# ---- no drive: the self-check refuses, no loop ------------------------------------------------
step no-drive
systemctl reset-failed "$fw"
ntel=$(find "$logs" -name "telemetry-*" | wc -l)
systemctl start "$fw" 2>/dev/null && fail "started without a drive"
is_state "$fw" active && fail "active without a drive"
sleep 2
is_state "$fw" failed && [ "$(prop "$fw" NRestarts)" = 0 ] ||
    fail "after a failed self-check: $(prop "$fw" ActiveState), NRestarts $(prop "$fw" NRestarts)"
[ "$(find "$logs" -name "telemetry-*" | wc -l)" = "$ntel" ] || fail "the firmware ran (a new telemetry file)"
journalctl -q -u "$fw" | tail -n 20 | grep -q 'Control process exited, code=exited, status=5' ||
    fail "no exit 5 from the self-check: $(journalctl -q -u "$fw" | tail -n 5)"
pass "ExecStartPre exit 5, unit failed, firmware never started, no restart"

# ---- a crash restarts -------------------------------------------------------------------
# From here on this instance runs without telemetry (its own env file, which
# the purge must also remove): less load on the one vCPU while dpkg runs.
step crash
printf 'ANKLE_FW_TELEMETRY=no\n' >/etc/ankle-ctl/ankle-fw-vcan0.env
start_drive
start_fw
pid=$mpid
tr '\0' ' ' </proc/"$pid"/cmdline | grep -q -- '--telemetry' && fail "--telemetry with ANKLE_FW_TELEMETRY=no"
systemctl kill --kill-whom=main --signal=SIGSEGV "$fw"
wait_for 60 sh -c "[ \"\$(systemctl show -P NRestarts $fw)\" = 1 ] && systemctl -q is-active $fw" ||
    fail "no restart after SIGSEGV: $(prop "$fw" ActiveState), NRestarts $(prop "$fw" NRestarts)"
remember_run
wait_for 20 in_fw_log "CALIBRATE -> STANDBY" || fail "the restarted firmware did not reach STANDBY"
pid2=$mpid
[ "$pid2" != "$pid" ] || fail "same pid after the restart"
pass "SIGSEGV to pid $pid: restarted once, pid $pid2 in STANDBY"

# ---- SIGUSR1 clears a latched fault --------------------------------------------------------
step reset
stop_drive
wait_for 20 in_fw_log "STANDBY -> FAULT" || fail "a silent drive did not fault"
systemctl kill --kill-whom=main --signal=SIGUSR1 "$fw"
wait_for 20 in_fw_log "reset (SIGUSR1) refused" || fail "no answer to the reset"
start_drive
sleep 0.5
in_fw_log "FAULT -> STANDBY" && fail "the fault cleared itself"
systemctl kill --kill-whom=main --signal=SIGUSR1 "$fw"
wait_for 20 in_fw_log "reset (SIGUSR1) accepted" || fail "the reset was not accepted with the drive back"
[ "$(prop "$fw" MainPID)" = "$pid2" ] && is_state "$fw" active || fail "SIGUSR1 ended or restarted it"
pass "refused while the drive was silent, accepted when it answered"

# ---- a reinstall keeps edited configuration and the running firmware ---------------------------
step reinstall
pid=$mpid
echo "# edited in the VM test" >>/etc/ankle-ctl/ankle-fw.env
sed -i 's/^name: .*/name: "vm-bench"/' /etc/ankle-ctl/device.yaml
ankle-fw config sign /etc/ankle-ctl/device.yaml >/dev/null || fail "cannot sign the edited device.yaml"
md5sum /etc/ankle-ctl/* >edited.md5
dpkg -i "$deb" >dpkg-re.out 2>&1 || { cat dpkg-re.out; fail "dpkg -i again: exit $?"; }
md5sum -c --quiet edited.md5 || fail "the reinstall changed edited configuration"
[ "$(prop "$fw" MainPID)" = "$pid" ] && is_state "$fw" active || fail "the reinstall stopped or restarted the firmware"
grep -q "keeps its old version" dpkg-re.out || fail "no note on the running firmware: $(cat dpkg-re.out)"
pass "edited ankle-fw.env and device.yaml kept, pid $pid still running"

# ---- remove: the instances stop ------------------------------------------------------------
# The running firmware latched a fault in this run (reset above): its stop
# ends with exit 3, and the unit says failed, not a restart.
step remove
frames=$(newest frames)
dpkg -r ankle-ctl >dpkg-r.out 2>&1 || { cat dpkg-r.out; fail "dpkg -r: exit $?"; }
is_state "$fw" active && fail "still running after dpkg -r"
is_state "$can" active && fail "ankle-can@vcan0 still active after dpkg -r"
tail -n 1 "$frames" | grep -q "$exit_frame" || fail "removed without the exit command: $(tail -n 1 "$frames")"
wait_for 20 in_sd_log "Main process exited, code=exited, status=3" ||
    fail "not exit 3 after a run with a fault: $(sd_log | tail -n 3)"
in_sd_log "Scheduled restart" && fail "restarted after the stop"
[ ! -e /usr/bin/ankle-fw ] || fail "/usr/bin/ankle-fw still there"
[ -f /etc/ankle-ctl/device.yaml ] || fail "dpkg -r removed the configuration (only a purge may)"
pass "firmware stopped (exit 3: a fault in its run) with the exit command, ankle-can stopped, configuration kept"
stop_drive

# ---- purge: nothing left ----------------------------------------------------------------------
step purge
dpkg -P ankle-ctl >dpkg-p.out 2>&1 || { cat dpkg-p.out; fail "dpkg -P: exit $?"; }
dpkg-query -W -f='${Status}' ankle-ctl 2>/dev/null | grep -q installed && fail "still known to dpkg"
[ ! -e /etc/ankle-ctl ] || fail "/etc/ankle-ctl left: $(ls -A /etc/ankle-ctl)"
[ ! -e $logs ] || fail "$logs left"
left=$(while read -r p; do { [ -f "$p" ] || [ -L "$p" ]; } && [ ! -d "$p" ] && echo "$p"; done <installed.list)
[ -z "$left" ] || fail "files left: $left"
links=$(find /etc/systemd/system -name 'ankle-*' | wc -l)
[ "$links" -eq 0 ] || fail "enablement links left: $(find /etc/systemd/system -name 'ankle-*')"
systemctl cat "$fw" >/dev/null 2>&1 && fail "the unit is still loadable"
pass "no file, configuration, log or enablement link left"

# ---- make install (PREFIX=/usr/local), unpacked from the host's staging ------------------------
step make-install
tar -xzf make-install.tar.gz -C / || fail "cannot unpack make-install.tar.gz"
printf 'ANKLE_FW_TELEMETRY=no\n' >/etc/ankle-ctl/ankle-fw-vcan0.env # less load, as above
systemctl daemon-reload
[ "$(prop "$fw" FragmentPath)" = /usr/local/lib/systemd/system/ankle-fw@.service ] ||
    fail "the unit is $(prop "$fw" FragmentPath)"
systemd-analyze verify "$can" "$fw" >verify-local.out 2>&1 || { cat verify-local.out; fail "verify: exit $?"; }
[ ! -s verify-local.out ] || { cat verify-local.out; fail "systemd-analyze verify warned"; }
start_drive
start_fw
frames=$(newest frames)
tr '\0' ' ' </proc/"$mpid"/cmdline | grep -q '^/usr/local/bin/ankle-fw run ' || fail "not /usr/local/bin/ankle-fw"
systemctl stop "$fw"
wait_for 20 in_sd_log "Deactivated successfully" || fail "not a clean end: $(sd_log | tail -n 3)"
tail -n 1 "$frames" | grep -q "$exit_frame" || fail "the last frame is not the exit command"
pass "units from /usr/local/lib/systemd/system verified, started, stopped with the exit command"
exit 0
