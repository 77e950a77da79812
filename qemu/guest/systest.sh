#!/bin/bash
# The system test, run inside the booted qemu guest from the payload disk by
# kpnslam-payload.service. Every step prints one line on the serial console:
#   KPNSLAM-STEP <name> PASS|FAIL|SKIP <detail>
# and qemu/run-systest.sh on the host checks them. Later steps still run after
# a failure where they do not depend on it, so one boot reports everything.
#
#   systest.sh <payload dir>    (kpnslam_*.deb, fake-sysfs/, slamd-*.conf, replay/)
set -u
payload=${1:?usage: systest.sh <payload dir>}
failed=0
say() { echo "$*" >/dev/console; }
step() {  # step <name> PASS|FAIL|SKIP <detail...>
    local name=$1 result=$2
    shift 2
    say "KPNSLAM-STEP $name $result $*"
    [ "$result" != FAIL ] || failed=1
}
ms_since() { echo $(( ($(date +%s%N) - $1) / 1000000 )); }

# --- boot -----------------------------------------------------------------
# Kernel + initramfs until systemd starts, and until multi-user.target is
# reached (systemd-analyze time would wait for this very unit, which is part
# of the boot transaction).
usec() { systemctl show "$@" --value; }
userspace=$(usec -p UserspaceTimestampMonotonic)
multiuser=$(usec -p ActiveEnterTimestampMonotonic multi-user.target)
if [ "${multiuser:-0}" -gt 0 ]; then
    step boot PASS "$(awk -v u="$userspace" -v m="$multiuser" 'BEGIN {
        printf "systemd started at %.1f s, multi-user.target at %.1f s", u / 1e6, m / 1e6 }')"
else
    step boot FAIL "multi-user.target not reached: $(systemctl is-system-running 2>&1)"
fi
say "KPNSLAM-INFO kernel $(uname -r) $(uname -m), $(nproc) cpus"

# --- a trivial Type=notify unit --------------------------------------------
# Proves sd_notify readiness works on this image independently of slamd.
t0=$(date +%s%N)
if systemd-run --quiet --unit=kpnslam-notify-probe -p Type=notify -p NotifyAccess=all \
        /bin/sh -c 'sleep 1; systemd-notify --ready --status="probe ready"; exec sleep 600'; then
    state=$(systemctl show -p ActiveState --value kpnslam-notify-probe)
    text=$(systemctl show -p StatusText --value kpnslam-notify-probe)
    if [ "$state" = active ] && [ "$text" = "probe ready" ]; then
        step notify-unit PASS "READY after $(ms_since "$t0") ms, STATUS='$text'"
    else
        step notify-unit FAIL "state=$state status='$text'"
    fi
    systemctl stop kpnslam-notify-probe
else
    step notify-unit FAIL "systemd-run of a Type=notify unit failed"
fi

# --- the package ------------------------------------------------------------
deb=$(ls "$payload"/kpnslam_*.deb 2>/dev/null | head -1)
if [ -z "$deb" ]; then
    step install FAIL "no kpnslam_*.deb on the payload disk"
else
    t0=$(date +%s%N)
    if out=$(dpkg -i "$deb" 2>&1); then
        detail="$(basename "$deb") in $(ms_since "$t0") ms"
        getent passwd slam >/dev/null || { step install FAIL "$detail, but no slam user"; deb=; }
        conffiles=$(dpkg-query -W -f='${Conffiles}' kpnslam | awk 'NF {print $1}' | tr '\n' ' ')
        [ -n "$deb" ] && step install PASS "$detail; user $(id slam); conffiles: $conffiles"
    else
        step install FAIL "dpkg -i: $(tail -3 <<<"$out" | tr '\n' ' ')"
        deb=
    fi
fi

# --- vivid: the kernel's virtual V4L2 camera --------------------------------
if modprobe vivid n_devs=1 2>/dev/null; then
    for _ in $(seq 50); do [ -e /dev/video0 ] && break; sleep 0.2; done
    if [ -e /dev/video0 ]; then
        # A mmap stream of 30 frames, as the daemon's V4L2 backend would read it.
        frames=$(v4l2-ctl -d /dev/video0 --stream-mmap=4 --stream-count=30 --stream-to=/dev/null 2>&1 \
                 | tr -cd '<' | wc -c)
        card=$(v4l2-ctl -d /dev/video0 --info 2>/dev/null | awk -F': ' '/Card type/ {print $2}')
        if [ "$frames" -ge 30 ]; then
            step vivid PASS "/dev/video0 '$card': $frames frames through v4l2-ctl --stream-mmap"
        else
            step vivid FAIL "/dev/video0 '$card': $frames of 30 frames"
        fi
    else
        step vivid FAIL "modprobe vivid gave no /dev/video0"
    fi
else
    step vivid FAIL "modprobe vivid failed: $(modprobe vivid 2>&1 | tail -1)"
fi

# --- slamd ------------------------------------------------------------------
daemon_steps="slam-start slamctl-status profile-c v4l2-capture v4l2-reconnect slam-stop"
if [ -z "$deb" ] || [ ! -x /usr/bin/slamd ] || [ ! -x /usr/bin/slamctl ]; then
    for s in $daemon_steps; do step "$s" SKIP "slamd/slamctl not installed by the package"; done
else
    . "$payload/daemon-steps.sh"
fi

exit $failed
