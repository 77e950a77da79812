# Shared part of toolchains/armhf.cmake and toolchains/aarch64.cmake: a Debian
# cross compiler (g++-<triplet>, same GCC 12 as the sysroot's libstdc++) against
# a Debian 12 sysroot made by scripts/sysroot.sh. The caller sets
# KPNSLAM_TRIPLET, KPNSLAM_SYSROOT_ARCH and KPNSLAM_TARGET_FLAGS first.
#
# The sysroot is taken, in order, from -DKPNSLAM_SYSROOT=..., the environment
# variable KPNSLAM_SYSROOT, or /var/cache/kpnslam/sysroot-<arch>.
set(CMAKE_SYSTEM_NAME Linux)

if(NOT KPNSLAM_SYSROOT)
    if(DEFINED ENV{KPNSLAM_SYSROOT})
        set(KPNSLAM_SYSROOT "$ENV{KPNSLAM_SYSROOT}")
    else()
        set(KPNSLAM_SYSROOT "/var/cache/kpnslam/sysroot-${KPNSLAM_SYSROOT_ARCH}")
    endif()
endif()
if(NOT EXISTS "${KPNSLAM_SYSROOT}/usr/lib/${KPNSLAM_TRIPLET}")
    message(FATAL_ERROR
        "kpnslam toolchain: no ${KPNSLAM_TRIPLET} sysroot at '${KPNSLAM_SYSROOT}' "
        "(expected usr/lib/${KPNSLAM_TRIPLET} inside it); "
        "build it with scripts/sysroot.sh ${KPNSLAM_SYSROOT_ARCH} or set KPNSLAM_SYSROOT")
endif()
# Re-read in try_compile projects, which see neither the cache nor -D values.
set(ENV{KPNSLAM_SYSROOT} "${KPNSLAM_SYSROOT}")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES KPNSLAM_SYSROOT)

set(CMAKE_SYSROOT "${KPNSLAM_SYSROOT}")
set(CMAKE_C_COMPILER ${KPNSLAM_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${KPNSLAM_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${KPNSLAM_TRIPLET})
set(CMAKE_C_FLAGS_INIT "${KPNSLAM_TARGET_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${KPNSLAM_TARGET_FLAGS}")

# Libraries, headers and CMake packages from the sysroot only; programs
# (protoc-like generators, pkg-config) from the host.
set(CMAKE_FIND_ROOT_PATH "${KPNSLAM_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (libsystemd, libv4l2, libcamera) must read the target's .pc files
# and prefix the paths it returns with the sysroot.
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_LIBDIR}
    "${KPNSLAM_SYSROOT}/usr/lib/${KPNSLAM_TRIPLET}/pkgconfig:${KPNSLAM_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${KPNSLAM_SYSROOT}")

# Test executables (and gtest_discover_tests at build time) run under
# qemu-user, with the sysroot as the dynamic loader's root.
find_program(KPNSLAM_QEMU_USER NAMES ${KPNSLAM_QEMU_NAME}-static ${KPNSLAM_QEMU_NAME})
if(KPNSLAM_QEMU_USER)
    set(CMAKE_CROSSCOMPILING_EMULATOR "${KPNSLAM_QEMU_USER};-L;${KPNSLAM_SYSROOT}")
endif()
