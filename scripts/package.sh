#!/usr/bin/env bash
# Builds the kpnslam .deb for one architecture and checks what is inside.
#
#   scripts/package.sh amd64|armhf|aarch64     prints the .deb path on stdout
#
# armhf/aarch64 reuse the cross preset's tree (build/<arch>, which already
# installs to /usr and /etc); amd64 uses build/package-amd64, a release tree
# without tests and benchmarks, so that the developer's build/release keeps
# its /usr/local prefix.
#
#   KPNSLAM_PACKAGE_BUILD_DIR  build tree to use instead (e.g. build/h-armhf:
#                              several people building on one machine)
#   KPNSLAM_PACKAGE_NO_TESTS   1: configure a cross tree without tests and
#                              benchmarks (only what the package installs)
#   KPNSLAM_JOBS               parallel jobs (default nproc)
# ccache (/var/cache/kpnslam/ccache, as scripts/cross-test.sh) is used when
# installed.
set -euo pipefail
cd "$(dirname "$0")/.."
arch=${1:?usage: package.sh amd64|armhf|aarch64}
jobs=${KPNSLAM_JOBS:-$(nproc)}
. scripts/ccache-env.sh

case "$arch" in
    amd64)
        dir=${KPNSLAM_PACKAGE_BUILD_DIR:-build/package-amd64}
        cmake --preset release -B "$dir" "${launcher[@]}" -DCMAKE_INSTALL_PREFIX=/usr -DCMAKE_INSTALL_SYSCONFDIR=/etc \
            -DKPNSLAM_BUILD_TESTS=OFF -DKPNSLAM_BUILD_BENCHMARKS=OFF >&2 ;;
    armhf | aarch64)
        dir=${KPNSLAM_PACKAGE_BUILD_DIR:-build/$arch}
        notests=()
        [ "${KPNSLAM_PACKAGE_NO_TESTS:-0}" != 1 ] || notests=(-DKPNSLAM_BUILD_TESTS=OFF -DKPNSLAM_BUILD_BENCHMARKS=OFF)
        scripts/sysroot.sh "$arch" >/dev/null
        cmake --preset "$arch" -B "$dir" "${launcher[@]}" "${notests[@]}" >&2 ;;
    *) echo "package.sh: unknown architecture '$arch' (expected amd64, armhf or aarch64)" >&2; exit 2 ;;
esac
cmake --build "$dir" -j "$jobs" >&2
rm -rf "$dir/packages"
(cd "$dir" && cpack -G DEB >&2)
deb=$(find "$dir/packages" -maxdepth 1 -name 'kpnslam_*.deb' -print -quit)
[ -n "$deb" ] || { echo "package.sh: cpack wrote no kpnslam_*.deb under $dir/packages" >&2; exit 1; }

# What the firmware path needs from the package, checked here so that a
# missing install() rule fails the build, not the board.
contents=$(dpkg-deb --contents "$deb")
fail=0
need() {  # need <regex> <what>
    grep -Eq "$1" <<<"$contents" || { echo "package.sh: $deb has no $2 (no path matches '$1')" >&2; fail=1; }
}
need ' \./usr/lib/sysusers\.d/kpnslam\.conf$' "sysusers.d entry for the slam user"
need ' \./etc/kpnslam/' "configuration under /etc/kpnslam"
[ ! -d daemon/src ] || need ' \./usr/bin/slamd$' "slamd binary"
[ ! -d daemon/src ] || need ' \./usr/bin/slamctl$' "slamctl binary"
if compgen -G 'systemd/*.service' >/dev/null; then need ' \./usr/lib/systemd/system/.*\.service$' "systemd unit"; fi
if compgen -G 'udev/*.rules' >/dev/null; then need ' \./usr/lib/udev/rules\.d/.*\.rules$' "udev rule"; fi
dpkg-deb --ctrl-tarfile "$deb" | tar -t | grep -q '^\./conffiles$' \
    || { echo "package.sh: $deb has no conffiles list" >&2; fail=1; }
[ "$(dpkg-deb --field "$deb" Architecture)" = "$(case $arch in aarch64) echo arm64 ;; *) echo "$arch" ;; esac)" ] \
    || { echo "package.sh: $deb has Architecture $(dpkg-deb --field "$deb" Architecture), expected $arch" >&2; fail=1; }
[ $fail -eq 0 ] || exit 1
echo "package.sh: $deb ($(du -h "$deb" | cut -f1), $(grep -c . <<<"$contents") entries)" >&2
echo "$deb"
