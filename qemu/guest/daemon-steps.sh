# The slamd part of the guest system test, sourced by systest.sh once the
# package has installed slamd and slamctl (step(), say(), ms_since() and
# $payload come from there).
#
# Written against issue #6's interface (slam.service Type=notify, slamctl
# status / profile set, the trajectory written on stop into the state
# directory). The daemon's configuration for the two runs comes from the
# payload: slamd/replay.conf (a replay input, sysfs root
# /run/kpnslam-sysfs) and slamd/v4l2.conf (the V4L2 backend on /dev/video0),
# each copied over /etc/kpnslam/slamd.conf before the start it is for.

sysfs=/run/kpnslam-sysfs
state=/var/lib/kpnslam

use_config() {  # use_config <name>: 0 when payload/slamd/<name> is in place
    local src="$payload/slamd/$1"
    [ -f "$src" ] || return 1
    install -m 0644 "$src" /etc/kpnslam/slamd.conf
}

# slam-start: on a replay input, READY within the unit's start timeout.
# The guest has no cpufreq, so the daemon's sysfs root is a copy of the fake
# XU4 tree (the payload disk is read-only).
rm -rf "$sysfs" && cp -r "$payload/fake-sysfs" "$sysfs" && chown -R slam:slam "$sysfs"
if ! use_config replay.conf; then
    step slam-start FAIL "no slamd/replay.conf on the payload (qemu/guest/slamd/)"
else
    t0=$(date +%s%N)
    if systemctl start slam.service; then
        step slam-start PASS "READY after $(ms_since "$t0") ms; STATUS='$(systemctl show -p StatusText --value slam.service)'"
    else
        step slam-start FAIL "systemctl start slam: $(journalctl -u slam.service -n 5 --no-pager | tr '\n' ' ')"
    fi
fi

# slamctl-status: tracking, with a frame rate.
sleep 10
status=$(slamctl status 2>&1)
say "KPNSLAM-INFO slamctl status:"
while IFS= read -r l; do say "KPNSLAM-INFO   $l"; done <<<"$status"
if grep -qi 'tracking' <<<"$status" && grep -qiE 'fps[^0-9]*[1-9][0-9]*(\.[0-9]+)?|[0-9]+(\.[0-9]+)? *fps' <<<"$status"; then
    step slamctl-status PASS "$(grep -iE 'state|tracking|fps' <<<"$status" | head -3 | tr '\n' ' ')"
else
    step slamctl-status FAIL "no tracking state or fps in: $(head -5 <<<"$status" | tr '\n' ' ')"
fi

# profile-c: the paper's C point, big 1.6 GHz / LITTLE 0.8 GHz, written into
# the fake tree (scaling_setspeed with the userspace governor, else min/max).
khz() {  # khz <policy>: the frequency the policy is pinned to
    local p="$sysfs/devices/system/cpu/cpufreq/$1"
    if [ "$(cat "$p/scaling_governor")" = userspace ]; then cat "$p/scaling_setspeed"
    else echo "$(cat "$p/scaling_min_freq")-$(cat "$p/scaling_max_freq")"; fi
}
if out=$(slamctl profile set C 2>&1); then
    big=$(khz policy4) little=$(khz policy0)
    if { [ "$big" = 1600000 ] || [ "$big" = 1600000-1600000 ]; } &&
       { [ "$little" = 800000 ] || [ "$little" = 800000-800000 ]; }; then
        step profile-c PASS "policy4=$big kHz policy0=$little kHz; $(slamctl status 2>&1 | grep -i profile | head -1)"
    else
        step profile-c FAIL "fake sysfs has policy4=$big policy0=$little after 'slamctl profile set C' ($out)"
    fi
else
    step profile-c FAIL "slamctl profile set C: $out"
fi

# v4l2-capture: the daemon's V4L2 backend on vivid's /dev/video0.
if [ ! -e /dev/video0 ]; then
    step v4l2-capture FAIL "no /dev/video0 (see the vivid step)"
elif ! use_config v4l2.conf; then
    step v4l2-capture FAIL "no slamd/v4l2.conf on the payload (qemu/guest/slamd/)"
elif ! systemctl restart slam.service; then
    step v4l2-capture FAIL "restart on V4L2: $(journalctl -u slam.service -n 5 --no-pager | tr '\n' ' ')"
else
    sleep 10
    frames=$(slamctl --json status 2>/dev/null | grep -oE '"frames"[^0-9]*[0-9]+' | grep -oE '[0-9]+$' | head -1)
    if [ "${frames:-0}" -gt 0 ]; then
        step v4l2-capture PASS "$frames frames from /dev/video0 in 10 s"
    else
        step v4l2-capture FAIL "no frames counted from /dev/video0: $(slamctl status 2>&1 | head -3 | tr '\n' ' ')"
    fi
fi

# slam-stop: SIGTERM drains the network and writes the trajectory.
t0=$(date +%s%N)
if systemctl stop slam.service; then
    traj=$(find "$state" -name '*traj*' -newer /etc/kpnslam/slamd.conf -size +0 2>/dev/null | head -1)
    if [ -n "$traj" ]; then
        step slam-stop PASS "stopped in $(ms_since "$t0") ms; $traj, $(wc -l <"$traj") poses"
    else
        step slam-stop FAIL "stopped, but no non-empty trajectory under $state"
    fi
else
    step slam-stop FAIL "systemctl stop slam failed"
fi
