#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>

#include "device_layer.h"

namespace slamd {

int SystemDeviceLayer::open(const char* path, int flags) {
    const int fd = ::open(path, flags | O_CLOEXEC);
    return fd < 0 ? -errno : fd;
}

int SystemDeviceLayer::close(int fd) { return ::close(fd) < 0 ? -errno : 0; }

int SystemDeviceLayer::ioctl(int fd, unsigned long request, void* arg) {
    int r;
    do {
        r = ::ioctl(fd, request, arg);
    } while (r < 0 && errno == EINTR);
    return r < 0 ? -errno : r;
}

void* SystemDeviceLayer::mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* err) {
    void* p = ::mmap(nullptr, length, prot, flags, fd, offset);
    if (p == MAP_FAILED) {
        *err = errno;
        return nullptr;
    }
    return p;
}

int SystemDeviceLayer::munmap(void* addr, std::size_t length) { return ::munmap(addr, length) < 0 ? -errno : 0; }

int SystemDeviceLayer::poll(struct pollfd* fds, nfds_t n, int timeoutMs) {
    const int r = ::poll(fds, n, timeoutMs);
    return r < 0 ? -errno : r;
}

}  // namespace slamd
