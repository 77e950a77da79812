# Firmware packaging: install rules for what a board needs besides the
# binaries (systemd units, udev rules, the slam system user) and a CPack DEB
# package for the host or the cross target. scripts/package.sh drives it with
# CMAKE_INSTALL_PREFIX=/usr and CMAKE_INSTALL_SYSCONFDIR=/etc, so that config/
# lands in /etc/kpnslam and is marked as conffiles.
#
# The unit and rule directories (relative to the install prefix, or absolute)
# are cache variables so that a distribution build (meta-kpnslam passes
# ${systemd_system_unitdir}) can place them.
set(KPNSLAM_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING
    "Where systemd/*.service, *.socket are installed")
set(KPNSLAM_UDEV_RULESDIR "lib/udev/rules.d" CACHE STRING
    "Where udev/*.rules are installed")
set(KPNSLAM_SYSUSERSDIR "lib/sysusers.d" CACHE STRING
    "Where the sysusers.d file that declares the slam user is installed")

file(GLOB kpnslam_units CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/systemd/*.service ${PROJECT_SOURCE_DIR}/systemd/*.socket
    ${PROJECT_SOURCE_DIR}/systemd/*.target ${PROJECT_SOURCE_DIR}/systemd/*.path)
file(GLOB kpnslam_udev_rules CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/udev/*.rules)
install(FILES ${kpnslam_units} DESTINATION ${KPNSLAM_SYSTEMD_UNITDIR})
install(FILES ${kpnslam_udev_rules} DESTINATION ${KPNSLAM_UDEV_RULESDIR})
install(FILES ${PROJECT_SOURCE_DIR}/packaging/sysusers.d/kpnslam.conf
        DESTINATION ${KPNSLAM_SYSUSERSDIR})
# Debian armhf's ATLAS (under Ceres) needs an executable stack; see the file.
if(CMAKE_LIBRARY_ARCHITECTURE STREQUAL "arm-linux-gnueabihf" AND kpnslam_units)
    install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/armhf-execstack.conf
            DESTINATION ${KPNSLAM_SYSTEMD_UNITDIR}/slam.service.d)
endif()

# --- Debian package ---------------------------------------------------------
# Architecture from the target triplet, not from the build host's dpkg.
if(CMAKE_LIBRARY_ARCHITECTURE STREQUAL "arm-linux-gnueabihf")
    set(kpnslam_deb_arch armhf)
elseif(CMAKE_LIBRARY_ARCHITECTURE STREQUAL "aarch64-linux-gnu")
    set(kpnslam_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "x86_64")
    set(kpnslam_deb_arch amd64)
else()
    set(kpnslam_deb_arch "${CMAKE_SYSTEM_PROCESSOR}")
endif()

# Files under config/ become /etc/kpnslam/... conffiles: dpkg keeps local
# edits on upgrade. Only meaningful when the sysconf dir is /etc.
set(kpnslam_conffiles "")
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "/etc")
    file(GLOB_RECURSE kpnslam_config_files RELATIVE ${PROJECT_SOURCE_DIR}/config
         CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*)
    list(SORT kpnslam_config_files)
    foreach(f IN LISTS kpnslam_config_files)
        string(APPEND kpnslam_conffiles "/etc/kpnslam/${f}\n")
    endforeach()
endif()
set(kpnslam_control_dir ${PROJECT_BINARY_DIR}/packaging/debian)
file(WRITE ${kpnslam_control_dir}/conffiles "${kpnslam_conffiles}")
foreach(script postinst prerm postrm)
    configure_file(${PROJECT_SOURCE_DIR}/packaging/debian/${script}
                   ${kpnslam_control_dir}/${script} COPYONLY)
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME kpnslam)
set(CPACK_PACKAGE_VENDOR "kpnslam")
set(CPACK_PACKAGE_CONTACT "kpnslam firmware team <firmware@kpnslam.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "slamd runs monocular ORB SLAM as a Kahn Process Network on a drone's companion\ncomputer; slamctl controls it. Includes the systemd units, the udev rule for\nthe camera and the default configuration.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${kpnslam_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Explicit runtime libraries (bookworm names, the same on every architecture)
# rather than dpkg-shlibdeps, which cannot resolve a cross sysroot without a
# dpkg database; qemu/run-systest.sh proves the list by installing the
# package with apt on a clean armhf image and starting slamd.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, adduser, systemd, udev,
     libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406,
     libopencv-features2d406, libopencv-calib3d406, libceres3, libyaml-cpp0.7,
     libsystemd0, libv4l-0, libcamera0.0.3")
string(REGEX REPLACE "\n +" " " CPACK_DEBIAN_PACKAGE_DEPENDS "${CPACK_DEBIAN_PACKAGE_DEPENDS}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${kpnslam_control_dir}/conffiles ${kpnslam_control_dir}/postinst
    ${kpnslam_control_dir}/prerm ${kpnslam_control_dir}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
# Only what install() rules name; no test or benchmark binaries.
set(CPACK_STRIP_FILES TRUE)
include(CPack)

# --- the package's system test ----------------------------------------------
# qemu/run-systest.sh boots an emulated armhf (or aarch64) Debian image,
# installs this package in it and runs slamd under systemd; label `qemu`.
# Opt-in: the first run builds the image under emulation (many minutes), so
# plain CI leaves it out; -DKPNSLAM_QEMU_SYSTEST=armhf registers it.
set(KPNSLAM_QEMU_SYSTEST "" CACHE STRING
    "Register the qemu-system test for this architecture (armhf or aarch64; empty: none)")
if(KPNSLAM_QEMU_SYSTEST AND KPNSLAM_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
    add_test(NAME qemu_systest_${KPNSLAM_QEMU_SYSTEST}
             COMMAND ${PROJECT_SOURCE_DIR}/qemu/run-systest.sh ${KPNSLAM_QEMU_SYSTEST}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(qemu_systest_${KPNSLAM_QEMU_SYSTEST} PROPERTIES
        LABELS qemu TIMEOUT 3600 RUN_SERIAL TRUE)
endif()
