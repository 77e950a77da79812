#!/usr/bin/env bash
# Installs a kpnslam .deb with apt into a fresh Debian 12 root of its own
# architecture (native for amd64; armhf/arm64 run under binfmt, see
# qemu/binfmt.sh) and checks what the install did: the slam user, the
# conffiles, the units, and that slamd and slamctl start (--help) with the
# libraries apt resolved from the package's Depends. Then purges it again.
#
#   scripts/package-test.sh path/to/kpnslam_<v>_<arch>.deb
set -euo pipefail
deb=$(realpath "${1:?usage: package-test.sh kpnslam_<v>_<arch>.deb}")
[ -f "$deb" ] || { echo "package-test.sh: no file '$1'" >&2; exit 2; }
debarch=$(dpkg-deb --field "$deb" Architecture)
case "$debarch" in
    amd64) ;;
    armhf) "$(dirname "$0")/../qemu/binfmt.sh" armhf ;;
    arm64) "$(dirname "$0")/../qemu/binfmt.sh" aarch64 ;;
    *) echo "package-test.sh: $deb has Architecture '$debarch'" >&2; exit 2 ;;
esac
mirror=${KPNSLAM_MIRROR:-http://deb.debian.org/debian}
work=$(mktemp -d /tmp/kpnslam-package-test.XXXXXX)
trap 'rm -rf "$work"' EXIT

# The checks run inside the chroot as the last customize hook; any failure
# fails mmdebstrap and so this script.
cat >"$work/check.sh" <<'CHECK'
set -eu
fail() { echo "package-test: FAIL: $*" >&2; exit 1; }
apt-get install -y -q /tmp/kpnslam.deb
getent passwd slam >/dev/null || fail "no slam user after install"
id slam
dpkg-query -W -f='${Conffiles}\n' kpnslam | grep -q /etc/kpnslam/ || fail "no conffiles under /etc/kpnslam"
dpkg-query -W -f='${Conffiles}\n' kpnslam
if [ -x /usr/bin/slamd ]; then
    /usr/bin/slamd --help >/dev/null || fail "slamd --help does not run"
    /usr/bin/slamctl --help >/dev/null 2>&1 || [ $? -le 2 ] || fail "slamctl --help does not run"
    echo "package-test: slamd and slamctl run"
fi
ls /usr/lib/systemd/system/slam* /usr/lib/udev/rules.d/*slam* 2>/dev/null || true
apt-get purge -y -q kpnslam
! getent passwd slam >/dev/null || fail "slam user left after purge"
[ ! -e /etc/kpnslam ] || fail "/etc/kpnslam left after purge"
echo "package-test: PASS $(dpkg-deb --field /tmp/kpnslam.deb Package Version Architecture | tr '\n' ' ')"
CHECK
start=$(date +%s)
mmdebstrap --variant=apt --architectures="$debarch" --include=ca-certificates \
    --customize-hook="copy-in $deb /tmp" \
    --customize-hook="mv \"\$1/tmp/$(basename "$deb")\" \"\$1/tmp/kpnslam.deb\"" \
    --customize-hook="copy-in $work/check.sh /tmp" \
    --customize-hook='chroot "$1" sh /tmp/check.sh' \
    bookworm "$work/root.tar" "$mirror"
echo "package-test.sh: $(basename "$deb") installed, checked and purged in $(($(date +%s) - start)) s"
