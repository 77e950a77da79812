#!/usr/bin/env bash
# Cross builds and emulated tests, the last stage of scripts/test.sh:
# for each architecture, build (or reuse) the sysroot, configure and build the
# release tree with toolchains/<arch>.cmake, and run ctest under qemu-user.
#
# The emulated run leaves out the `dataset` and `integration` labels (whole
# SLAM runs: ORB under qemu-user is ~40x slower than native) and the `qemu`
# label (the booted qemu-system test, qemu/run-systest.sh); `unit` runs.
#
#   KPNSLAM_CROSS_ARCHES   architectures to build (default "armhf aarch64")
#   KPNSLAM_JOBS           parallel jobs (default nproc)
#   KPNSLAM_CROSS_PACKAGE  1: also build the .deb for each architecture
#   KPNSLAM_CROSS_CMAKE_ARGS  extra -D options for the configure step
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${KPNSLAM_JOBS:-$(nproc)}
arches=${KPNSLAM_CROSS_ARCHES:-armhf aarch64}

stage() {  # stage <name> <command...>: runs it and prints how long it took
    local name=$1 start rc=0
    shift
    start=$(date +%s)
    "$@" || rc=$?
    echo "cross-test: $name: $(($(date +%s) - start)) s (exit $rc)" >&2
    return $rc
}

. scripts/ccache-env.sh

for arch in $arches; do
    stage "$arch sysroot" scripts/sysroot.sh "$arch" >/dev/null
    # shellcheck disable=SC2086 # KPNSLAM_CROSS_CMAKE_ARGS is a list of -D options
    stage "$arch configure" cmake --preset "$arch" "${launcher[@]}" ${KPNSLAM_CROSS_CMAKE_ARGS:-} >/dev/null
    stage "$arch build" cmake --build --preset "$arch" -j "$jobs"
    stage "$arch ctest under qemu-user" ctest --preset "$arch" -j "$jobs"
    if [ "${KPNSLAM_CROSS_PACKAGE:-0}" = 1 ]; then
        stage "$arch package" scripts/package.sh "$arch"
    fi
done
