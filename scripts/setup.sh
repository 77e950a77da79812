#!/usr/bin/env bash
# Installs every Debian 12 package that kpnslam needs to build, test and run.
# Non-interactive and idempotent: packages already present are left alone.
set -euo pipefail

packages=(
    build-essential cmake ninja-build pkg-config git python3
    libeigen3-dev libopencv-dev libceres-dev
    libyaml-cpp-dev nlohmann-json3-dev libboost-dev
    libsystemd-dev libv4l-dev libcamera-dev
    libgtest-dev libgmock-dev libbenchmark-dev
    clang libclang-rt-dev
    mmdebstrap arch-test qemu-user-static binfmt-support qemu-system-arm e2fsprogs g++-arm-linux-gnueabihf g++-aarch64-linux-gnu ccache
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "setup: all ${#packages[@]} packages present"
    exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
