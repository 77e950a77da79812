# 64-bit ARM boards, Cortex-A53 baseline (ARMv8-A): the oldest core of the
# aarch64 boards the product targets, so the binaries run on all of them.
#   cmake --preset aarch64   (after scripts/sysroot.sh aarch64)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(KPNSLAM_TRIPLET aarch64-linux-gnu)
set(KPNSLAM_SYSROOT_ARCH aarch64)
set(KPNSLAM_QEMU_NAME qemu-aarch64)
set(KPNSLAM_TARGET_FLAGS "-mcpu=cortex-a53")
include(${CMAKE_CURRENT_LIST_DIR}/debian-sysroot.cmake)
