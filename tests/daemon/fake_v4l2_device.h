#pragma once
// A V4L2 capture device in memory, under the DeviceLayer interface: the
// formats it offers, padded strides, mmap buffers, driver timestamps and
// sequence numbers, and a device that can be unplugged (ENODEV on every
// open descriptor, ENOENT on open) and plugged back. Frames appear when the
// test calls produce(). Bound to the test's thread.

#include <linux/videodev2.h>

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "device_layer.h"

namespace slamd::test {

class FakeV4l2Device : public DeviceLayer {
public:
    FakeV4l2Device(std::vector<uint32_t> formats, int width, int height, int stridePad = 0);

    // The image frame `seq` shows (8-bit gray, the device's size).
    cv::Mat expected(uint64_t seq) const;
    // Fills up to `n` queued buffers with the next frames; returns how many.
    int produce(int n);
    void unplug();
    void plug() { present_ = true; }
    void setCaptureCapable(bool c) { capture_ = c; }

    int opens() const { return opens_; }
    int mapped() const { return mapped_; }
    uint32_t format() const { return fourcc_; }

    int open(const char* path, int flags) override;
    int close(int fd) override;
    int ioctl(int fd, unsigned long request, void* arg) override;
    void* mmap(std::size_t length, int prot, int flags, int fd, off_t offset, int* err) override;
    int munmap(void* addr, std::size_t length) override;
    int poll(struct pollfd* fds, nfds_t n, int timeoutMs) override;

private:
    struct Done {
        uint32_t index;
        uint32_t bytes;
        uint64_t seq;
    };
    bool alive(int fd) const { return present_ && fd == fd_ && generation_ == fdGeneration_; }
    int bytesPerPixel() const { return fourcc_ == V4L2_PIX_FMT_YUYV ? 2 : 1; }

    std::vector<uint32_t> formats_;
    int width_, height_, pad_;
    uint32_t fourcc_ = 0;
    bool present_ = true;
    bool capture_ = true;
    bool streaming_ = false;
    int fd_ = -1;
    int nextFd_ = 100;
    int generation_ = 0, fdGeneration_ = 0;
    int opens_ = 0;
    int mapped_ = 0;
    std::size_t bufSize_ = 0;
    std::vector<std::vector<uint8_t>> buffers_;
    std::deque<uint32_t> queued_;
    std::deque<Done> done_;
    uint64_t seq_ = 0;
};

}  // namespace slamd::test
