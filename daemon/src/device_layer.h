#pragma once
// The system calls the V4L2 source makes, behind an interface so the tests
// can put a fake camera underneath (formats, buffers, timestamps, a device
// that disappears). Return values follow the kernel convention of the
// libcamera code base: >= 0 on success, -errno on failure; mmap returns
// nullptr and sets *err. SystemDeviceLayer forwards to the real calls.

#include <poll.h>

#include <cstddef>
#include <sys/types.h>

namespace slamd {

class DeviceLayer {
public:
    virtual ~DeviceLayer() = default;
    virtual int open(const char* path, int flags) = 0;
    virtual int close(int fd) = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
    virtual void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* err) = 0;
    virtual int munmap(void* addr, std::size_t length) = 0;
    virtual int poll(struct pollfd* fds, nfds_t n, int timeoutMs) = 0;
};

class SystemDeviceLayer : public DeviceLayer {
public:
    int open(const char* path, int flags) override;
    int close(int fd) override;
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* err) override;
    int munmap(void* addr, std::size_t length) override;
    int poll(struct pollfd* fds, nfds_t n, int timeoutMs) override;
};

}  // namespace slamd
