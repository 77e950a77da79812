SUMMARY = "On-board monocular visual SLAM as a Kahn Process Network"
DESCRIPTION = "slamd runs monocular ORB SLAM as a Kahn Process Network on a \
drone's companion computer and picks a power profile from the battery state; \
slamctl is its client. Ships the systemd units, the udev rule for the camera, \
the slam system user and the default configuration."
HOMEPAGE = "${KPNSLAM_GIT_URI}"
# Proprietary firmware component: no licence file to checksum.
LICENSE = "CLOSED"

# The repository is set by the image's configuration (local.conf or a distro
# layer), e.g. KPNSLAM_GIT_URI = "git://git.example.com/kpnslam.git;protocol=ssh".
KPNSLAM_GIT_URI ??= "git://localhost/kpnslam.git;protocol=file"
KPNSLAM_BRANCH ??= "main"
SRC_URI = "${KPNSLAM_GIT_URI};branch=${KPNSLAM_BRANCH}"
SRCREV ??= "${AUTOREV}"
PV = "0.1.0+git${SRCPV}"
S = "${WORKDIR}/git"

# Build-time libraries; the names are meta-oe's (libcamera: meta-multimedia).
DEPENDS = "\
    libeigen opencv ceres-solver glog gflags yaml-cpp nlohmann-json boost \
    systemd v4l-utils libcamera \
"

inherit cmake pkgconfig systemd useradd

# Tests and benchmarks run in the project's CI (natively and under
# qemu-user), not in the image build; the project's own toolchain files are
# not used: the cmake class supplies Yocto's toolchain and its TUNE flags
# (meta-odroid's odroid-xu4: DEFAULTTUNE = "cortexa15thf-neon-vfpv4").
EXTRA_OECMAKE = "\
    -DKPNSLAM_BUILD_TESTS=OFF \
    -DKPNSLAM_BUILD_BENCHMARKS=OFF \
    -DKPNSLAM_DATA_DIR=/nonexistent \
    -DCMAKE_INSTALL_SYSCONFDIR=${sysconfdir} \
    -DKPNSLAM_SYSTEMD_UNITDIR=${systemd_system_unitdir} \
    -DKPNSLAM_UDEV_RULESDIR=${nonarch_base_libdir}/udev/rules.d \
    -DKPNSLAM_SYSUSERSDIR=${nonarch_libdir}/sysusers.d \
"

# The daemon's user: created at rootfs time (useradd), in the video group
# for /dev/video* and /dev/slam-camera.
USERADD_PACKAGES = "${PN}"
USERADD_PARAM:${PN} = "--system --user-group --groups video \
    --home-dir ${localstatedir}/lib/slam --no-create-home \
    --shell ${base_sbindir}/nologin slam"

SYSTEMD_SERVICE:${PN} = "slam.service slam.socket"
SYSTEMD_AUTO_ENABLE:${PN} = "enable"

FILES:${PN} += "\
    ${systemd_system_unitdir}/slam.service \
    ${systemd_system_unitdir}/slam.socket \
    ${nonarch_base_libdir}/udev/rules.d \
    ${nonarch_libdir}/sysusers.d \
    ${sysconfdir}/kpnslam \
"
CONFFILES:${PN} = "\
    ${sysconfdir}/kpnslam/slamd.conf \
    ${sysconfdir}/kpnslam/profiles/xu4.yaml \
"

RDEPENDS:${PN} = "udev"
