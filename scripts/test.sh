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
