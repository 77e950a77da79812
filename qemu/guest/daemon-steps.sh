# The slamd part of the guest system test, sourced by systest.sh once the
# package has installed slamd and slamctl (step(), say(), ms_since() and
# $payload come from there).
#
# The package's slam.service runs as shipped, with one runtime drop-in per
# run that replaces only the ExecStart line's options (slamd --help): first a
# replay of the synthetic room_loop scene, then the V4L2 backend on vivid's
# /dev/video0. The guest has no cpufreq, so the sysfs root is a writable copy
# of the fake XU4 tree (the payload disk is read-only).

sysfs=/run/kpnslam-sysfs
dropin=/run/systemd/system/slam.service.d/kpnslam-systest.conf
# The steps test the service around the pipeline (start, status, profiles,
# capture), so they run the passthrough backend (--backend null): the
# shipped default, backend = kpn, needs a calibration for vivid's camera
# and runs SLAM many times slower under emulation.
# payload/slamd-args: extra options from the host (KPNSLAM_SYSTEST_SLAMD_ARGS,
# e.g. --backend kpn --set daemon.calibration=...), given after and so
# overriding these.
common="--sysfs-root $sysfs --set daemon.exit_at_end=false --backend null $(cat "$payload/slamd-args" 2>/dev/null)"

# Besides ExecStart: the unit's ProtectSystem=strict leaves /run read-only,
# so the fake tree is made writable for it; and the watchdog and the start
# and stop timeouts are relaxed, because software-emulated ARM runs the
# pipeline many times slower than the board (the shipped WatchdogSec,
# TimeoutStopSec and systemd's 90 s start timeout are for real hardware;
# slamd took 44 s to READY here with the passthrough backend).
run_with() {  # run_with <slamd options...>: the drop-in for the next start
    mkdir -p "$(dirname "$dropin")"
    printf '[Service]\nExecStart=\nExecStart=/usr/bin/slamd %s\nReadWritePaths=%s\nWatchdogSec=120s\nTimeoutStartSec=300s\nTimeoutStopSec=180s\n' \
        "$*" "$sysfs" >"$dropin"
    systemctl daemon-reload
}

# Emulation speed varies with the host's load (boot alone took 70 to 260 s),
# so the steps poll with a deadline instead of sleeping a fixed time.
# poll_status <seconds> <test>: runs `slamctl status` into $status every 2 s
# until <test> (a function reading $status) succeeds or <seconds> pass; sets
# $waited (ms). Returns the test's result.
poll_status() {
    local limit=$1 test=$2 t0
    t0=$(date +%s%N)
    while :; do
        status=$(slamctl status 2>&1)
        if "$test"; then waited=$(ms_since "$t0"); return 0; fi
        waited=$(ms_since "$t0")
        [ "$waited" -lt $((limit * 1000)) ] || return 1
        sleep 2
    done
}
journal() { journalctl -u slam.service -n "${1:-5}" --no-pager -o cat | tr '\n' ' '; }
state_dir() { systemctl show -p StateDirectory --value slam.service | awk '{print "/var/lib/" $1}'; }

rm -rf "$sysfs" && cp -r "$payload/fake-sysfs" "$sysfs" && chown -R slam:slam "$sysfs"

# slam-start: READY (Type=notify) on a replay input.
if [ ! -f /usr/lib/systemd/system/slam.service ] && [ ! -f /lib/systemd/system/slam.service ]; then
    step slam-start FAIL "the package has no slam.service"
else
    run_with --replay synthetic:room_loop --rate 1 $common
    t0=$(date +%s%N)
    if systemctl start slam.service; then
        step slam-start PASS "READY after $(ms_since "$t0") ms; STATUS='$(systemctl show -p StatusText --value slam.service)'"
    else
        step slam-start FAIL "systemctl start slam: $(journal)"
    fi
fi

# slamctl-status: a tracking state and a frame rate above zero (the rate
# needs two processed frames; polled for up to 120 s).
tracking_and_fps() {
    tracking=$(sed -nE 's/^ *tracking: *(.*)$/\1/p' <<<"$status" | head -1)
    fps=$(sed -nE 's/.* ([0-9]+(\.[0-9]+)?) fps.*/\1/p' <<<"$status" | head -1)
    [ -n "$tracking" ] && awk -v f="${fps:-0}" 'BEGIN { exit !(f > 0) }'
}
poll_status 120 tracking_and_fps
ok=$?
say "KPNSLAM-INFO slamctl status (after $waited ms):"
while IFS= read -r l; do say "KPNSLAM-INFO   $l"; done <<<"$status"
if [ $ok -eq 0 ]; then
    step slamctl-status PASS "tracking=$tracking fps=$fps after $waited ms"
else
    step slamctl-status FAIL "tracking='$tracking' fps='$fps' in: $(head -5 <<<"$status" | tr '\n' ' ')"
fi

# profile-c: the shipped profile C (slam-dse's choice, config/profiles/xu4.yaml;
# its frequencies read from the installed file) in the fake tree
# (scaling_setspeed under the userspace governor, else min = max).
profiles=/etc/kpnslam/profiles/xu4.yaml
profile_khz() {  # profile_khz <profile> <cluster>: its freq_khz in $profiles
    awk -v p="$1" -v c="$2" '
        /^  - name: / { cur = $3 }
        cur == p && /freq_khz:/ && match($0, c ": *[0-9]+") {
            s = substr($0, RSTART, RLENGTH); sub(/.*: */, "", s); print s; exit
        }' "$profiles"
}
khz() {  # khz <policy>: the frequency the policy is pinned to
    local p="$sysfs/devices/system/cpu/cpufreq/$1"
    if [ "$(cat "$p/scaling_governor")" = userspace ]; then cat "$p/scaling_setspeed"
    elif [ "$(cat "$p/scaling_min_freq")" = "$(cat "$p/scaling_max_freq")" ]; then cat "$p/scaling_max_freq"
    else echo "$(cat "$p/scaling_min_freq")-$(cat "$p/scaling_max_freq")"; fi
}
want_big=$(profile_khz C big) want_little=$(profile_khz C little)
if [ -z "$want_big" ] || [ -z "$want_little" ]; then
    step profile-c FAIL "no freq_khz for profile C in $profiles"
elif out=$(slamctl profile set C 2>&1); then
    big=$(khz policy4) little=$(khz policy0)
    if [ "$big" = "$want_big" ] && [ "$little" = "$want_little" ]; then
        step profile-c PASS "policy4=$big kHz policy0=$little kHz; $(slamctl status 2>&1 | grep -i '^ *profile' | head -1)"
    else
        step profile-c FAIL "fake sysfs has policy4=$big policy0=$little after 'slamctl profile set C' ($out), $profiles says $want_big / $want_little"
    fi
else
    step profile-c FAIL "slamctl profile set C: $out"
fi

# v4l2-capture: the daemon's V4L2 backend on vivid's /dev/video0.
if [ ! -e /dev/video0 ]; then
    step v4l2-capture FAIL "no /dev/video0 (see the vivid step)"
else
    run_with --set capture.source=v4l2 --set v4l2.device=/dev/video0 $common
    # The restart stops the replay run, which writes its trajectory: shown
    # here, since the V4L2 run overwrites it (with backend = kpn the few
    # frames of vivid's test pattern processed under emulation gave no pose,
    # so an empty trajectory, in the run of 13 Dec 2026).
    replay_stamp=$(mktemp)
    restarted=0
    systemctl restart slam.service && restarted=1
    replay_traj=$(find "$(state_dir)" -name '*traj*' -newer "$replay_stamp" 2>/dev/null | head -1)
    rm -f "$replay_stamp"
    say "KPNSLAM-INFO replay run's trajectory: ${replay_traj:-none written}${replay_traj:+, $(wc -l <"$replay_traj") lines}"
    if [ $restarted -eq 0 ]; then
        step v4l2-capture FAIL "restart on V4L2: $(journal)"
    else
        # Frames counted within 60 s, then 10 s more of capture for the count.
        frames_counted() {
            frames=$(sed -nE 's/^ *frames: *([0-9]+) captured.*/\1/p' <<<"$status" | head -1)
            [ "${frames:-0}" -gt 0 ]
        }
        if poll_status 60 frames_counted; then
            first=$waited
            sleep 10
            status=$(slamctl status 2>&1)
            frames_counted
        fi
        if [ "${frames:-0}" -gt 0 ]; then
            step v4l2-capture PASS "first frame counted after $first ms, $frames frames 10 s later: $(grep -E '^ *(capture|rate|frames):' <<<"$status" | tr -s ' ' | tr '\n' ' ')"
        else
            step v4l2-capture FAIL "no frames counted from /dev/video0: $(slamctl status 2>&1 | head -4 | tr '\n' ' ') $(journal 3)"
        fi
    fi
fi

# v4l2-reconnect: vivid's Disconnect control emulates a USB unplug (every
# ioctl then fails with ENODEV, poll reports an error) and the device
# connects again once its last file handle is closed. slamd must close it,
# count the loss, reopen it and capture again, without a restart. The whole
# cycle can take less than the 2 s between two status polls, so the loss is
# read from the counter (capture.disconnects), not from a passing state.
captured() { sed -nE 's/^ *frames: *([0-9]+) captured.*/\1/p' <<<"$status" | head -1; }
cap_state() { sed -nE 's/^ *capture: .*\[(.*)\]$/\1/p' <<<"$status" | head -1; }
disconnects() { slamctl --json status 2>/dev/null | grep -o '"disconnects":[0-9]*' | head -1 | cut -d: -f2; }
if [ "${frames:-0}" -le 0 ]; then
    step v4l2-reconnect FAIL "no V4L2 capture to disconnect (see v4l2-capture)"
else
    status=$(slamctl status 2>&1)
    before=$(captured); before=${before:-0}
    lost_before=$(disconnects); lost_before=${lost_before:-0}
    if ! out=$(v4l2-ctl -d /dev/video0 --set-ctrl=disconnect=1 2>&1); then
        step v4l2-reconnect FAIL "vivid's disconnect control: $out"
    else
        is_back() {
            local n lost
            n=$(captured) lost=$(disconnects)
            [ "${lost:-0}" -gt "$lost_before" ] && [ "$(cap_state)" = streaming ] && [ "${n:-0}" -gt "$((before + 5))" ]
        }
        if poll_status 60 is_back; then
            step v4l2-reconnect PASS "lost and streaming again within $waited ms: disconnects $lost_before -> $(disconnects), $(captured) frames captured (was $before); $(journalctl -u slam.service -n 40 --no-pager -o cat | grep -E 'trying to get it back|camera is back' | head -2 | tr '\n' ' ')"
        else
            step v4l2-reconnect FAIL "60 s after the disconnect: capture '$(cap_state)', disconnects $lost_before -> $(disconnects), $(captured) frames (was $before): $(journal 6)"
        fi
    fi
fi

# slam-stop: SIGTERM drains the network and writes the trajectory.
t0=$(date +%s%N)
stamp=$(mktemp)
if systemctl stop slam.service; then
    dir=$(state_dir)
    traj=$(find "$dir" -name '*traj*' -newer "$stamp" -size +0 2>/dev/null | head -1)
    if [ -n "$traj" ]; then
        step slam-stop PASS "stopped in $(ms_since "$t0") ms; $traj, $(wc -l <"$traj") lines"
    else
        written=$(find "$dir" -name '*traj*' -newer "$stamp" 2>/dev/null | head -1)
        if [ -n "$written" ]; then why="$written is empty (no poses)"; else why="no new trajectory under '$dir'"; fi
        step slam-stop FAIL "stopped in $(ms_since "$t0") ms, but $why: $(journal 3)"
    fi
else
    step slam-stop FAIL "systemctl stop slam failed: $(journal)"
fi
rm -f "$stamp" "$dropin"

# On a failure, the daemon's own account on the console (the guest is gone
# after poweroff, and the snapshot keeps no journal).
if [ "$failed" -ne 0 ]; then
    say "KPNSLAM-INFO journal of slam.service (last 40 lines):"
    journalctl -u slam.service -n 40 --no-pager -o short-monotonic 2>&1 | while IFS= read -r l; do say "KPNSLAM-INFO   $l"; done
fi
