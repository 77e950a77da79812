#include "v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "kpn/log.h"
#include "pixel_convert.h"

namespace slamd {

namespace {

std::string err(int negErrno) { return std::strerror(-negErrno); }

}  // namespace

uint32_t fourccFromString(const std::string& s) {
    if (s.size() != 4) return 0;
    return v4l2_fourcc(s[0], s[1], s[2], s[3]);
}

std::string fourccToString(uint32_t f) {
    std::string s(4, ' ');
    for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)] = static_cast<char>((f >> (8 * i)) & 0xff);
    return s;
}

V4l2Source::V4l2Source(const V4l2Config& config, DeviceLayer& dev) : config_(config), dev_(dev) {}

V4l2Source::V4l2Source(const V4l2Config& config, std::unique_ptr<DeviceLayer> dev)
    : config_(config), ownedDev_(std::move(dev)), dev_(*ownedDev_) {}

V4l2Source::~V4l2Source() { stop(); }

std::string V4l2Source::describe() const {
    return "v4l2 " + config_.device + " " + std::to_string(config_.width) + "x" + std::to_string(config_.height) +
           (format_.empty() ? "" : " " + format_);
}

kpn::Status V4l2Source::start() {
    for (const auto& f : config_.formats)
        if (f != "GREY" && f != "YUYV" && f != "MJPG")
            return kpn::Error("v4l2: format '" + f + "' not supported (expected GREY, YUYV or MJPG)");
    auto st = openDevice();
    started_ = st.ok();
    return st;
}

kpn::Status V4l2Source::openDevice() {
    absent_ = false;
    const int fd = dev_.open(config_.device.c_str(), O_RDWR | O_NONBLOCK);
    if (fd < 0) {
        absent_ = fd == -ENOENT || fd == -ENODEV || fd == -ENXIO;
        return kpn::Error(config_.device + ": cannot open: " + err(fd));
    }
    fd_ = fd;
    v4l2_capability cap{};
    if (int r = dev_.ioctl(fd_, VIDIOC_QUERYCAP, &cap); r < 0) {
        closeDevice();
        return kpn::Error(config_.device + ": VIDIOC_QUERYCAP failed: " + err(r) + " (not a V4L2 device?)");
    }
    const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
        closeDevice();
        return kpn::Error(config_.device + ": not a video capture device with streaming I/O");
    }
    if (auto st = negotiate(); !st) {
        closeDevice();
        return st;
    }
    if (auto st = setupBuffers(); !st) {
        closeDevice();
        return st;
    }
    KPN_LOG_INFO("v4l2") << config_.device << ": streaming " << format_ << " " << width_ << "x" << height_;
    return {};
}

kpn::Status V4l2Source::negotiate() {
    for (const auto& name : config_.formats) {
        v4l2_format fmt{};
        fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        fmt.fmt.pix.width = static_cast<uint32_t>(config_.width);
        fmt.fmt.pix.height = static_cast<uint32_t>(config_.height);
        fmt.fmt.pix.pixelformat = fourccFromString(name);
        fmt.fmt.pix.field = V4L2_FIELD_NONE;
        if (int r = dev_.ioctl(fd_, VIDIOC_S_FMT, &fmt); r < 0) {
            if (r == -EBUSY) return kpn::Error(config_.device + ": VIDIOC_S_FMT: device busy");
            continue;
        }
        if (fmt.fmt.pix.pixelformat != fourccFromString(name)) continue;  // driver offered another one
        fourcc_ = fmt.fmt.pix.pixelformat;
        format_ = name;
        width_ = static_cast<int>(fmt.fmt.pix.width);
        height_ = static_cast<int>(fmt.fmt.pix.height);
        stride_ = static_cast<int>(fmt.fmt.pix.bytesperline);
        if (stride_ == 0) stride_ = width_ * (name == "YUYV" ? 2 : 1);
        if (width_ != config_.width || height_ != config_.height)
            KPN_LOG_WARN("v4l2") << config_.device << ": asked " << config_.width << "x" << config_.height
                                 << ", driver gives " << width_ << "x" << height_;
        v4l2_streamparm parm{};
        parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        parm.parm.capture.timeperframe.numerator = 1000;
        parm.parm.capture.timeperframe.denominator = static_cast<uint32_t>(config_.fps * 1000.0);
        if (dev_.ioctl(fd_, VIDIOC_S_PARM, &parm) < 0)
            KPN_LOG_INFO("v4l2") << config_.device << ": frame rate not settable; using the driver's";
        return {};
    }
    std::string list;
    for (const auto& f : config_.formats) list += (list.empty() ? "" : ", ") + f;
    return kpn::Error(config_.device + ": none of the formats " + list + " is offered");
}

kpn::Status V4l2Source::setupBuffers() {
    v4l2_requestbuffers req{};
    req.count = static_cast<uint32_t>(config_.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (int r = dev_.ioctl(fd_, VIDIOC_REQBUFS, &req); r < 0)
        return kpn::Error(config_.device + ": VIDIOC_REQBUFS (mmap) failed: " + err(r));
    if (req.count < 2) return kpn::Error(config_.device + ": driver granted only " + std::to_string(req.count) + " buffers");
    for (uint32_t i = 0; i < req.count; ++i) {
        v4l2_buffer buf{};
        buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buf.memory = V4L2_MEMORY_MMAP;
        buf.index = i;
        if (int r = dev_.ioctl(fd_, VIDIOC_QUERYBUF, &buf); r < 0)
            return kpn::Error(config_.device + ": VIDIOC_QUERYBUF " + std::to_string(i) + ": " + err(r));
        int e = 0;
        void* p = dev_.mmap(buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(buf.m.offset), &e);
        if (!p) return kpn::Error(config_.device + ": mmap of buffer " + std::to_string(i) + ": " + std::strerror(e));
        buffers_.push_back({p, buf.length});
        if (int r = dev_.ioctl(fd_, VIDIOC_QBUF, &buf); r < 0)
            return kpn::Error(config_.device + ": VIDIOC_QBUF " + std::to_string(i) + ": " + err(r));
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (int r = dev_.ioctl(fd_, VIDIOC_STREAMON, &type); r < 0)
        return kpn::Error(config_.device + ": VIDIOC_STREAMON: " + err(r));
    return {};
}

void V4l2Source::closeDevice() {
    if (fd_ < 0) return;
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    dev_.ioctl(fd_, VIDIOC_STREAMOFF, &type);  // fails harmlessly on a vanished device
    for (auto& b : buffers_) dev_.munmap(b.data, b.length);
    buffers_.clear();
    dev_.close(fd_);
    fd_ = -1;
}

ReadResult V4l2Source::disconnected(const std::string& why) {
    closeDevice();
    return {ReadStatus::Disconnected, {}, why};
}

ReadResult V4l2Source::read(int timeoutMs) {
    if (!started_) return {ReadStatus::EndOfStream, {}, "not started"};
    if (fd_ < 0) return {ReadStatus::Disconnected, {}, "device closed after it disappeared"};
    pollfd pfd{fd_, POLLIN, 0};
    const int n = dev_.poll(&pfd, 1, timeoutMs);
    if (n < 0 && n != -EINTR) return disconnected("poll failed: " + err(n));
    if (n <= 0) return {ReadStatus::Timeout, {}, {}};
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (int r = dev_.ioctl(fd_, VIDIOC_DQBUF, &buf); r < 0) {
        if (r == -EAGAIN) return {ReadStatus::Timeout, {}, {}};
        return disconnected(r == -ENODEV ? "device disappeared (ENODEV)" : "VIDIOC_DQBUF: " + err(r));
    }
    if (buf.index >= buffers_.size()) return disconnected("driver returned buffer index " + std::to_string(buf.index));
    const auto* data = static_cast<const uint8_t*>(buffers_[buf.index].data);
    const std::size_t bytes = std::min<std::size_t>(buf.bytesused, buffers_[buf.index].length);
    kpn::Result<cv::Mat> img = fourcc_ == V4L2_PIX_FMT_GREY   ? grayFromGrey(data, bytes, width_, height_, stride_)
                               : fourcc_ == V4L2_PIX_FMT_YUYV ? grayFromYuyv(data, bytes, width_, height_, stride_)
                                                              : grayFromMjpeg(data, bytes, width_, height_);
    ReadResult out;
    if ((buf.flags & V4L2_BUF_FLAG_ERROR) || !img) {
        ++corrupt_;
        KPN_LOG_WARN("v4l2") << config_.device << ": frame " << buf.sequence << " dropped: "
                             << (img ? std::string("driver flagged an error") : img.error().message);
        out.status = ReadStatus::Timeout;
    } else {
        out.status = ReadStatus::Frame;
        out.frame.gray = std::move(*img);
        out.frame.sequence = buf.sequence;
        out.frame.timestamp = static_cast<double>(buf.timestamp.tv_sec) + static_cast<double>(buf.timestamp.tv_usec) * 1e-6;
    }
    if (int r = dev_.ioctl(fd_, VIDIOC_QBUF, &buf); r < 0)
        return r == -ENODEV ? disconnected("device disappeared (ENODEV)") : disconnected("VIDIOC_QBUF: " + err(r));
    return out;
}

void V4l2Source::stop() {
    closeDevice();
    started_ = false;
}

}  // namespace slamd
