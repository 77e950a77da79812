#!/usr/bin/env bash
# The whole test suite, as README.md gives it and .ci/run calls it:
#   1. release build, every ctest label (dataset tests skip when ../shared/data is absent);
#   2. ThreadSanitizer build of kpn and its conformance suite.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${KPNSLAM_JOBS:-$(nproc)}

cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

cmake --preset tsan-kpn >/dev/null
cmake --build --preset tsan-kpn -j "$jobs"
ctest --preset tsan-kpn -j "$jobs"

# 3. Cross build for the XU4 (armhf) and its unit + integration tests under
#    qemu-arm (scripts/cross-test.sh, docs/cross.md). KPNSLAM_SKIP_CROSS=1
#    skips it; KPNSLAM_CROSS_ARCHES="armhf aarch64" adds the aarch64 build.
#    Benchmarks are left out here to keep CI short (the preset builds them).
if [ "${KPNSLAM_SKIP_CROSS:-0}" != 1 ]; then
    KPNSLAM_CROSS_ARCHES=${KPNSLAM_CROSS_ARCHES:-armhf} KPNSLAM_JOBS=$jobs \
        KPNSLAM_CROSS_CMAKE_ARGS=${KPNSLAM_CROSS_CMAKE_ARGS:--DKPNSLAM_BUILD_BENCHMARKS=OFF} \
        ./scripts/cross-test.sh
fi
