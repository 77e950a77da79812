#pragma once
// A V4L2 camera: memory-mapped streaming, poll-driven, driver timestamps,
// GREY / YUYV / MJPEG converted to 8-bit gray. When the device disappears
// (ENODEV) the source tears its buffers down and reports Disconnected; a
// device not there at start() is absent(). Getting it back is
// ReacquiringSource's job (every `reopenIntervalMs`), which slamd wraps
// around it; the SLAM map lives in the backend and is not touched.
// All system calls go through a DeviceLayer (borrowed, must outlive this).
// Bound to the capture thread.

#include <memory>
#include <string>
#include <vector>

#include "device_layer.h"
#include "frame_source.h"

namespace slamd {

struct V4l2Config {
    std::string device = "/dev/slam-camera";
    int width = 752;
    int height = 480;
    double fps = 20.0;
    std::vector<std::string> formats{"GREY", "YUYV", "MJPG"};  // preference order
    int buffers = 4;
    int reopenIntervalMs = 500;  // for the ReacquiringSource around it
};

class V4l2Source : public FrameSource {
public:
    V4l2Source(const V4l2Config& config, DeviceLayer& dev);
    // Owning variant (the daemon passes a SystemDeviceLayer).
    V4l2Source(const V4l2Config& config, std::unique_ptr<DeviceLayer> dev);
    ~V4l2Source() override;
    V4l2Source(const V4l2Source&) = delete;
    V4l2Source& operator=(const V4l2Source&) = delete;

    std::string describe() const override;
    bool live() const override { return true; }
    kpn::Status start() override;
    ReadResult read(int timeoutMs) override;
    void stop() override;
    bool absent() const override { return absent_; }

    // The negotiated format as a fourcc string, empty before streaming.
    const std::string& format() const { return format_; }
    int width() const { return width_; }
    int height() const { return height_; }
    uint64_t corruptFrames() const { return corrupt_; }

private:
    struct Buffer {
        void* data = nullptr;
        std::size_t length = 0;
    };

    kpn::Status openDevice();
    kpn::Status negotiate();
    kpn::Status setupBuffers();
    void closeDevice();
    ReadResult disconnected(const std::string& why);

    V4l2Config config_;
    std::unique_ptr<DeviceLayer> ownedDev_;
    DeviceLayer& dev_;
    int fd_ = -1;
    bool started_ = false;
    std::vector<Buffer> buffers_;
    std::string format_;
    uint32_t fourcc_ = 0;
    int width_ = 0, height_ = 0, stride_ = 0;
    bool absent_ = false;
    uint64_t corrupt_ = 0;
};

// "GREY" <-> V4L2 fourcc.
uint32_t fourccFromString(const std::string& s);
std::string fourccToString(uint32_t fourcc);

}  // namespace slamd
