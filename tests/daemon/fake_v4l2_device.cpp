#include "fake_v4l2_device.h"

#include <cerrno>
#include <cstring>

#include <opencv2/imgcodecs.hpp>

namespace slamd::test {

namespace {
constexpr off_t kOffsetStep = 1 << 20;
}

FakeV4l2Device::FakeV4l2Device(std::vector<uint32_t> formats, int width, int height, int stridePad)
    : formats_(std::move(formats)), width_(width), height_(height), pad_(stridePad) {}

cv::Mat FakeV4l2Device::expected(uint64_t seq) const {
    // Smooth enough for JPEG to keep, different in every frame.
    cv::Mat m(height_, width_, CV_8UC1);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            m.at<uint8_t>(y, x) = static_cast<uint8_t>((x / 2 + y + static_cast<int>(seq) * 9) % 200 + 20);
    return m;
}

void FakeV4l2Device::unplug() {
    present_ = false;
    streaming_ = false;
    ++generation_;  // descriptors opened before are dead for good
    queued_.clear();
    done_.clear();
}

int FakeV4l2Device::produce(int n) {
    int made = 0;
    while (made < n && present_ && streaming_ && !queued_.empty()) {
        const uint32_t idx = queued_.front();
        queued_.pop_front();
        auto& buf = buffers_[idx];
        const uint64_t seq = seq_++;
        const cv::Mat img = expected(seq);
        uint32_t bytes = 0;
        const int stride = width_ * bytesPerPixel() + pad_;
        if (fourcc_ == V4L2_PIX_FMT_MJPEG) {
            std::vector<uint8_t> jpg;
            cv::imencode(".jpg", img, jpg, {cv::IMWRITE_JPEG_QUALITY, 95});
            std::memcpy(buf.data(), jpg.data(), jpg.size());
            bytes = static_cast<uint32_t>(jpg.size());
        } else {
            std::memset(buf.data(), 0xEE, buf.size());  // padding shows up if misread
            for (int y = 0; y < height_; ++y)
                for (int x = 0; x < width_; ++x) {
                    uint8_t* p = buf.data() + static_cast<std::size_t>(y * stride + x * bytesPerPixel());
                    p[0] = img.at<uint8_t>(y, x);
                    if (fourcc_ == V4L2_PIX_FMT_YUYV) p[1] = 128;
                }
            bytes = static_cast<uint32_t>(stride * height_);
        }
        done_.push_back({idx, bytes, seq});
        ++made;
    }
    return made;
}

int FakeV4l2Device::open(const char*, int) {
    if (!present_) return -ENOENT;
    ++opens_;
    fd_ = nextFd_++;
    fdGeneration_ = generation_;
    return fd_;
}

int FakeV4l2Device::close(int fd) {
    if (fd == fd_) {
        fd_ = -1;
        buffers_.clear();
    }
    return 0;
}

int FakeV4l2Device::ioctl(int fd, unsigned long request, void* arg) {
    if (!alive(fd)) return -ENODEV;
    switch (request) {
        case VIDIOC_QUERYCAP: {
            auto* cap = static_cast<v4l2_capability*>(arg);
            std::memset(cap, 0, sizeof *cap);
            std::strcpy(reinterpret_cast<char*>(cap->driver), "fake");
            cap->device_caps = (capture_ ? V4L2_CAP_VIDEO_CAPTURE : 0) | V4L2_CAP_STREAMING;
            cap->capabilities = cap->device_caps | V4L2_CAP_DEVICE_CAPS;
            return 0;
        }
        case VIDIOC_S_FMT: {
            auto* f = static_cast<v4l2_format*>(arg);
            bool offered = false;
            for (uint32_t x : formats_) offered = offered || x == f->fmt.pix.pixelformat;
            // Like real drivers: an unsupported format is replaced, not refused.
            fourcc_ = offered ? f->fmt.pix.pixelformat : formats_.front();
            f->fmt.pix.pixelformat = fourcc_;
            f->fmt.pix.width = static_cast<uint32_t>(width_);
            f->fmt.pix.height = static_cast<uint32_t>(height_);
            f->fmt.pix.bytesperline =
                fourcc_ == V4L2_PIX_FMT_MJPEG ? 0 : static_cast<uint32_t>(width_ * bytesPerPixel() + pad_);
            bufSize_ = static_cast<std::size_t>((width_ * 2 + pad_) * height_ + 65536);
            f->fmt.pix.sizeimage = static_cast<uint32_t>(bufSize_);
            return 0;
        }
        case VIDIOC_S_PARM:
            return 0;
        case VIDIOC_REQBUFS: {
            auto* r = static_cast<v4l2_requestbuffers*>(arg);
            if (r->memory != V4L2_MEMORY_MMAP) return -EINVAL;
            buffers_.assign(r->count, std::vector<uint8_t>(bufSize_));
            return 0;
        }
        case VIDIOC_QUERYBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            if (b->index >= buffers_.size()) return -EINVAL;
            b->length = static_cast<uint32_t>(bufSize_);
            b->m.offset = static_cast<uint32_t>(b->index * kOffsetStep);
            return 0;
        }
        case VIDIOC_QBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            if (b->index >= buffers_.size()) return -EINVAL;
            queued_.push_back(b->index);
            return 0;
        }
        case VIDIOC_DQBUF: {
            auto* b = static_cast<v4l2_buffer*>(arg);
            if (done_.empty()) return -EAGAIN;
            const Done d = done_.front();
            done_.pop_front();
            b->index = d.index;
            b->bytesused = d.bytes;
            b->sequence = static_cast<uint32_t>(d.seq);
            b->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
            // Driver time: 1000 s + 50 ms per frame.
            b->timestamp.tv_sec = static_cast<time_t>(1000 + d.seq / 20);
            b->timestamp.tv_usec = static_cast<suseconds_t>((d.seq % 20) * 50000);
            return 0;
        }
        case VIDIOC_STREAMON:
            streaming_ = true;
            return 0;
        case VIDIOC_STREAMOFF:
            streaming_ = false;
            queued_.clear();
            done_.clear();
            return 0;
        default:
            return -ENOTTY;
    }
}

void* FakeV4l2Device::mmap(std::size_t length, int, int, int fd, off_t offset, int* err) {
    const auto idx = static_cast<std::size_t>(offset / kOffsetStep);
    if (!alive(fd) || idx >= buffers_.size() || length > buffers_[idx].size()) {
        *err = ENODEV;
        return nullptr;
    }
    ++mapped_;
    return buffers_[idx].data();
}

int FakeV4l2Device::munmap(void*, std::size_t) {
    --mapped_;
    return 0;
}

int FakeV4l2Device::poll(struct pollfd* fds, nfds_t, int) {
    if (!alive(fds[0].fd)) {
        fds[0].revents = POLLERR | POLLHUP;
        return 1;
    }
    fds[0].revents = done_.empty() ? 0 : POLLIN;
    return done_.empty() ? 0 : 1;
}

}  // namespace slamd::test
