#!/usr/bin/env bash
# Builds (or reuses) a Debian 12 sysroot for cross-compiling kpnslam.
#
#   scripts/sysroot.sh armhf|aarch64     prints the sysroot path on stdout
#
# The armhf/arm64 -dev packages cannot be co-installed with the amd64 ones in
# bookworm (Ceres, glog/gflags and OpenCV's codec libraries conflict across
# architectures), so the target libraries live in a separate tree extracted by
# mmdebstrap. Extract mode runs no maintainer scripts; repair() does the three
# things they would have done that a cross build needs.
#
# Cache: ${KPNSLAM_CACHE:-/var/cache/kpnslam}/sysroot-<arch>-<hash>, where hash
# covers the package list and this script, so a changed list builds a new tree
# and an unchanged one is reused. sysroot-<arch> is a symlink to the current one
# (toolchains/*.cmake default to it).
set -euo pipefail

arch=${1:?usage: sysroot.sh armhf|aarch64}
case "$arch" in
    armhf) debarch=armhf; triplet=arm-linux-gnueabihf ;;
    aarch64 | arm64) arch=aarch64; debarch=arm64; triplet=aarch64-linux-gnu ;;
    *) echo "sysroot.sh: unknown architecture '$arch' (expected armhf or aarch64)" >&2; exit 2 ;;
esac

# The -dev packages the project's CMake finds. libopencv-dev as a whole,
# because OpenCVModules.cmake checks that every module's library exists.
packages=(
    libc6-dev libstdc++-12-dev
    libeigen3-dev libopencv-dev libceres-dev
    libyaml-cpp-dev nlohmann-json3-dev libboost-dev
    libsystemd-dev libv4l-dev libcamera-dev
    libgtest-dev libgmock-dev libbenchmark-dev
)
mirror=${KPNSLAM_MIRROR:-http://deb.debian.org/debian}
suite=bookworm

cache=${KPNSLAM_CACHE:-/var/cache/kpnslam}
hash=$( (echo "$debarch $suite $mirror ${packages[*]}"; cat "$0") | sha256sum | cut -c1-12)
root="$cache/sysroot-$arch-$hash"
link="$cache/sysroot-$arch"

log() { echo "sysroot.sh[$arch]: $*" >&2; }

# Extract mode leaves absolute symlinks (libfoo.so -> /lib/<triplet>/libfoo.so.1)
# that would point into the build host; make them relative to the tree.
relativize_links() {
    local l t
    while IFS= read -r -d '' l; do
        t=$(readlink "$l")
        ln -sfn "$(realpath -m -s --relative-to="$(dirname "$l")" "$root$t")" "$l"
    done < <(find "$root" -type l -lname '/*' -print0)
}

# update-alternatives normally creates libblas.so*/liblapack.so* in the
# multiarch directory; point them at the reference implementations.
blas_links() {
    local dir="$root/usr/lib/$triplet" lib impl
    for lib in blas lapack; do
        impl=$(find "$dir" -path "*/$lib/lib$lib.so.3" -print -quit)
        [ -n "$impl" ] || { log "no lib$lib.so.3 below $dir (is lib${lib}3 in the tree?)"; exit 1; }
        impl=${impl#"$dir"/}
        ln -sfn "$impl" "$dir/lib$lib.so.3"
        ln -sfn "lib$lib.so.3" "$dir/lib$lib.so"
    done
}

# Ceres exports its dependencies as absolute paths (/usr/lib/<triplet>/libspqr.so
# ...), which the cross linker would take from the host; re-root them.
reroot_cmake_paths() {
    local f
    while IFS= read -r -d '' f; do
        sed -i -E 's#([";])/usr/(lib|include)/#\1${CMAKE_SYSROOT}/usr/\2/#g' "$f"
    done < <(find "$root/usr/lib/$triplet/cmake/Ceres" -name '*.cmake' -print0)
}

build() {
    local tmp="$root.tmp"
    rm -rf "$tmp"
    mkdir -p "$cache"
    log "extracting ${#packages[@]} packages and their dependencies into $tmp"
    mmdebstrap --variant=extract --architectures="$debarch" \
        --include="$(IFS=,; echo "${packages[*]}")" \
        "$suite" "$tmp" "$mirror" >&2
    root=$tmp
    relativize_links
    blas_links
    reroot_cmake_paths
    # The sysroot is read-only build input; nothing needs the device nodes,
    # apt lists or docs that mmdebstrap left.
    rm -rf "$tmp/dev"/* "$tmp/var/lib/apt/lists"/* "$tmp/usr/share/doc" "$tmp/usr/share/man"
    root="$cache/sysroot-$arch-$hash"
    mv "$tmp" "$root"
    touch "$root/.kpnslam-sysroot-complete"
    # Older trees for this architecture are stale (another package list).
    find "$cache" -maxdepth 1 -name "sysroot-$arch-*" ! -path "$root" -exec rm -rf {} +
}

if [ ! -e "$root/.kpnslam-sysroot-complete" ]; then
    start=$(date +%s)
    build
    log "built in $(($(date +%s) - start)) s, $(du -sh "$root" | cut -f1)"
else
    log "reusing $root"
fi
ln -sfn "$(basename "$root")" "$link"
echo "$link"
