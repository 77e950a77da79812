#!/usr/bin/env bash
# Makes the kernel run armhf/arm64 ELF binaries through qemu-user-static, which
# mmdebstrap needs to run the maintainer scripts of a foreign root filesystem.
#   qemu/binfmt.sh armhf|aarch64
set -euo pipefail
case "${1:?usage: binfmt.sh armhf|aarch64}" in
    armhf) name=qemu-arm; debarch=armhf ;;
    aarch64) name=qemu-aarch64; debarch=arm64 ;;
    *) echo "binfmt.sh: unknown architecture '$1' (expected armhf or aarch64)" >&2; exit 2 ;;
esac
if [ ! -e /proc/sys/fs/binfmt_misc/register ]; then
    mount -t binfmt_misc binfmt_misc /proc/sys/fs/binfmt_misc \
        || { echo "binfmt.sh: cannot mount binfmt_misc on /proc/sys/fs/binfmt_misc" >&2; exit 1; }
fi
[ -e "/proc/sys/fs/binfmt_misc/$name" ] || update-binfmts --enable "$name"
arch-test "$debarch" >/dev/null \
    || { echo "binfmt.sh: arch-test $debarch fails: $debarch binaries do not run through $name" >&2; exit 1; }
