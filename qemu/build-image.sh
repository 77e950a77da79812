#!/usr/bin/env bash
# Builds (or reuses) a bootable Debian 12 image for the qemu system test.
#
#   qemu/build-image.sh armhf|aarch64     prints the image directory on stdout
#
# The directory holds rootfs.img (ext4, booted read-only-snapshot by
# run-systest.sh), vmlinuz and initrd.img. The image has systemd, udev, the
# kernel (whose modules include the vivid virtual V4L2 driver) and every
# runtime library the kpnslam .deb depends on, but not the .deb itself: the
# test installs that inside the guest, so each run proves that it installs.
#
# Cache: ${KPNSLAM_CACHE:-/var/cache/kpnslam}/image-<arch>-<hash>, the hash
# covering the package list, the guest files baked in and recipe_version,
# which is bumped whenever build() changes what it makes. (Not the whole
# script: a comment edit must not cost a rebuild of several minutes under
# emulation.) The body is in functions called from the last line, so editing
# the file while a build runs cannot change the running build.
set -euo pipefail
recipe_version=1

setup() {
    here=$(cd "$(dirname "$0")" && pwd)
    arch=${1:?usage: build-image.sh armhf|aarch64}
    case "$arch" in
        armhf) debarch=armhf; kernel=linux-image-armmp ;;
        aarch64) debarch=arm64; kernel=linux-image-arm64 ;;
        *) echo "build-image.sh: unknown architecture '$arch' (expected armhf or aarch64)" >&2; exit 2 ;;
    esac
    # Runtime libraries: the Depends of cmake/KpnslamPackaging.cmake.
    runtime=(
        libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406
        libopencv-features2d406 libopencv-calib3d406 libceres3 libyaml-cpp0.7
        libsystemd0 libv4l-0 libcamera0.0.3
    )
    packages=(
        systemd systemd-sysv udev kmod "$kernel" initramfs-tools adduser
        procps v4l-utils "${runtime[@]}"
    )
    mirror=${KPNSLAM_MIRROR:-http://deb.debian.org/debian}
    cache=${KPNSLAM_CACHE:-/var/cache/kpnslam}
    # Only the guest files baked into the image; systest.sh travels on the payload.
    baked=("$here/guest/kpnslam-payload" "$here/guest/kpnslam-payload.service")
    hash=$( (echo "$recipe_version $debarch ${packages[*]} $mirror"; cat "${baked[@]}") \
            | sha256sum | cut -c1-12)
    out="$cache/image-$arch-$hash"
}

log() { echo "build-image.sh[$arch]: $*" >&2; }

build() {
    "$here/binfmt.sh" "$arch"
    local start tmp size_mb
    start=$(date +%s)
    tmp="$out.tmp"
    rm -rf "$tmp"
    mkdir -p "$tmp"
    # Under emulation the initramfs dominates the build; MODULES=list with only
    # what qemu's virt board needs to mount the root takes minutes, not a
    # quarter of an hour (MODULES=most).
    mmdebstrap --variant=minbase --architectures="$debarch" \
        --include="$(IFS=,; echo "${packages[*]}")" \
        --setup-hook='mkdir -p "$1/etc/initramfs-tools/conf.d" "$1/usr/share/initramfs-tools/modules.d"' \
        --setup-hook='echo MODULES=list > "$1/etc/initramfs-tools/conf.d/kpnslam-qemu.conf"' \
        --setup-hook='printf "%s\n" virtio_mmio virtio_pci virtio_blk ext4 > "$1/usr/share/initramfs-tools/modules.d/kpnslam-qemu"' \
        --customize-hook="copy-in $here/guest/kpnslam-payload /usr/local/sbin" \
        --customize-hook="copy-in $here/guest/kpnslam-payload.service /etc/systemd/system" \
        --customize-hook='chroot "$1" systemctl enable kpnslam-payload.service' \
        --customize-hook='echo "LABEL=kpnslam-root / ext4 defaults 0 1" > "$1/etc/fstab"; echo kpnslam-qemu > "$1/etc/hostname"' \
        --customize-hook='chroot "$1" passwd -d root' \
        --customize-hook='rm -f "$1"/var/cache/apt/archives/*.deb "$1"/var/lib/apt/lists/*_Packages' \
        --customize-hook='mkdir -p "$1/.kpnslam-boot" && cp "$1"/boot/vmlinuz-* "$1/.kpnslam-boot/vmlinuz" && cp "$1"/boot/initrd.img-* "$1/.kpnslam-boot/initrd.img"' \
        bookworm "$tmp/rootfs" "$mirror" >&2
    mv "$tmp/rootfs/.kpnslam-boot/vmlinuz" "$tmp/rootfs/.kpnslam-boot/initrd.img" "$tmp/"
    rmdir "$tmp/rootfs/.kpnslam-boot"
    size_mb=$(( $(du -sm "$tmp/rootfs" | cut -f1) + 512 ))
    # stdout is the image folder for the caller; mke2fs says "Creating regular
    # file" there even with -q.
    mke2fs -q -t ext4 -L kpnslam-root -d "$tmp/rootfs" "$tmp/rootfs.img" "${size_mb}M" >&2
    rm -rf "$tmp/rootfs"
    touch "$tmp/.complete"
    find "$cache" -maxdepth 1 -name "image-$arch-*" ! -name "$(basename "$tmp")" -exec rm -rf {} +
    mv "$tmp" "$out"
    log "built in $(($(date +%s) - start)) s: $(du -sh "$out" | cut -f1)"
}

main() {
    setup "$@"
    if [ -e "$out/.complete" ]; then
        log "reusing $out"
    else
        build
    fi
    echo "$out"
}

main "$@"; exit
