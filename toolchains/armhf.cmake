# ODROID-XU4 (Exynos5422: Cortex-A15 + Cortex-A7, armhf). The same tuning as
# meta-odroid's DEFAULTTUNE "cortexa15thf-neon-vfpv4"; the A7 cores run the
# A15 code (same ARMv7-A + VFPv4 + NEON instruction set).
#   cmake --preset armhf     (after scripts/sysroot.sh armhf)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(KPNSLAM_TRIPLET arm-linux-gnueabihf)
set(KPNSLAM_SYSROOT_ARCH armhf)
set(KPNSLAM_QEMU_NAME qemu-arm)
# -Wno-psabi: GCC notes every std::vector/std::map iterator passed by value
# that its 7.1 ABI fix changed (hundreds per build); everything here and in
# the sysroot is built by GCC 12, so there is nothing to mix.
set(KPNSLAM_TARGET_FLAGS "-mcpu=cortex-a15 -mfpu=neon-vfpv4 -mfloat-abi=hard -Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/debian-sysroot.cmake)
