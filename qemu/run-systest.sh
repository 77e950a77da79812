#!/usr/bin/env bash
# The firmware system test: boot a Debian 12 ARM image under qemu-system
# (software emulation), install the project's .deb inside it and run
# qemu/guest/systest.sh there; check each step it reports on the serial
# console and exit non-zero on any failure, missing step or timeout.
#
#   qemu/run-systest.sh armhf|aarch64
#
#   KPNSLAM_SYSTEST_DEB          the .deb to test (default: scripts/package.sh <arch>)
#   KPNSLAM_SYSTEST_ALLOW_SKIP   1: steps the guest skips (slamd not in the
#                                package yet) do not fail the run
#   KPNSLAM_SYSTEST_TIMEOUT      seconds for the whole boot (default 1800)
#   KPNSLAM_SYSTEST_SMP          guest CPUs (default 8, the XU4's: its mappings pin to CPUs 0-7)
#   KPNSLAM_SYSTEST_OUT          folder for console.log and the payload (default build/systest-<arch>)
#   KPNSLAM_SYSTEST_SLAMD_ARGS   extra slamd options in the guest (e.g. --backend kpn)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
arch=${1:?usage: run-systest.sh armhf|aarch64}
case "$arch" in
    armhf) qemu=(qemu-system-arm -M virt -cpu cortex-a15) ;;
    aarch64) qemu=(qemu-system-aarch64 -M virt -cpu cortex-a53) ;;
    *) echo "run-systest.sh: unknown architecture '$arch' (expected armhf or aarch64)" >&2; exit 2 ;;
esac
out=${KPNSLAM_SYSTEST_OUT:-$root/build/systest-$arch}
log() { echo "run-systest.sh[$arch]: $*" >&2; }

deb=${KPNSLAM_SYSTEST_DEB:-}
[ -n "$deb" ] || deb=$("$root/scripts/package.sh" "$arch")
[ -f "$deb" ] || { log "no package at '$deb'"; exit 1; }
image=$("$here/build-image.sh" "$arch")

# The payload disk: what this run tests, separate from the cached image,
# which boots as a snapshot and stays pristine.
rm -rf "$out"
mkdir -p "$out/payload"
cp "$here/guest/systest.sh" "$here/guest/daemon-steps.sh" "$out/payload/"
cp "$deb" "$out/payload/"
"$here/fake-sysfs.sh" "$out/payload/fake-sysfs"
printf '%s\n' "${KPNSLAM_SYSTEST_SLAMD_ARGS:-}" >"$out/payload/slamd-args"
mke2fs -q -t ext4 -L kpnslam-data -d "$out/payload" "$out/payload.img" 256M

log "booting $image with $(basename "$deb")"
start=$(date +%s%N)
set +e
timeout "${KPNSLAM_SYSTEST_TIMEOUT:-1800}" "${qemu[@]}" \
    -smp "${KPNSLAM_SYSTEST_SMP:-8}" -m 1024 \
    -kernel "$image/vmlinuz" -initrd "$image/initrd.img" \
    -append "root=LABEL=kpnslam-root ro console=ttyAMA0 quiet systemd.show_status=1" \
    -drive if=none,id=root,format=raw,snapshot=on,file="$image/rootfs.img" \
    -device virtio-blk-device,drive=root \
    -drive if=none,id=data,format=raw,readonly=on,file="$out/payload.img" \
    -device virtio-blk-device,drive=data \
    -nic none -display none -monitor none -serial stdio -no-reboot </dev/null \
    | while IFS= read -r line; do
        t=$(( ($(date +%s%N) - start) / 100000000 ))
        printf '[%5d.%d] %s\n' $((t / 10)) $((t % 10)) "${line%$'\r'}"
    done | tee "$out/console.log" >&2
qemu_rc=${PIPESTATUS[0]}
set -e

# --- check the transcript -----------------------------------------------------
required=(boot notify-unit install vivid slam-start slamctl-status profile-c v4l2-capture v4l2-reconnect slam-stop)
fail=0
echo "run-systest.sh[$arch]: summary (host seconds since qemu start)"
for s in "${required[@]}"; do
    line=$(grep -m1 "KPNSLAM-STEP $s " "$out/console.log" || true)
    # The console interleaves other output (getty's prompt) before the marker.
    result=$(sed -nE "s/.*KPNSLAM-STEP $s ([A-Z]+).*/\1/p" <<<"$line")
    case "$result" in
        PASS) ;;
        SKIP) [ "${KPNSLAM_SYSTEST_ALLOW_SKIP:-0}" = 1 ] || fail=1 ;;
        "") line="KPNSLAM-STEP $s MISSING (not reported)"; fail=1 ;;
        *) fail=1 ;;
    esac
    echo "  $line"
done
grep -q 'KPNSLAM-SYSTEST-DONE' "$out/console.log" \
    || { echo "  guest did not finish (qemu exit $qemu_rc; 124 = timeout)"; fail=1; }
echo "run-systest.sh[$arch]: $([ $fail -eq 0 ] && echo PASSED || echo FAILED), transcript in $out/console.log"
exit $fail
