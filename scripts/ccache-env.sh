# Sourced by scripts/cross-test.sh and scripts/package.sh: when ccache is
# installed, sets `launcher` to the CMake arguments that compile through it,
# with the cache outside the clone (/var/cache/kpnslam/ccache unless
# CCACHE_DIR or KPNSLAM_CACHE say otherwise), so a second run on the same
# machine (each CI run is a fresh clone) recompiles only what changed.
launcher=()
if command -v ccache >/dev/null; then
    export CCACHE_DIR=${CCACHE_DIR:-${KPNSLAM_CACHE:-/var/cache/kpnslam}/ccache}
    export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-4G}
    # Paths relative to the clone, so a clone in another folder still hits.
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
