#pragma once
// A camera through libcamera (written against Debian 12's 0.0.3; see
// docs/daemon.md for what changes in newer releases). Picks the camera by id
// or the first one, configures one stream in a format whose first plane is
// 8-bit luma (R8, YUV420, NV12), and runs the request loop: every completed
// request's Y plane is copied out and the request is queued again at once.
// libcamera completes requests on its own thread; the newest frame waits in
// a one-slot mailbox for read(), older ones are counted as dropped there.
// A removed camera makes read() return Disconnected; no camera (or not the
// configured one) at start() is absent(). start() after stop() begins again
// with a fresh CameraManager, which enumerates the cameras anew: that is how
// ReacquiringSource, which slamd wraps around this, gets a camera back.
// start/read/stop from one thread; the completion handler is internal.

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "frame_source.h"

namespace libcamera {
class Camera;
class CameraManager;
class FrameBufferAllocator;
class FrameBuffer;
class Request;
class Stream;
}  // namespace libcamera

namespace slamd {

struct LibcameraConfig {
    std::string cameraId;  // empty: the first camera
    int width = 752;
    int height = 480;
    std::vector<std::string> formats{"R8", "YUV420", "NV12"};
    int buffers = 4;
    int reopenIntervalMs = 500;  // for the ReacquiringSource around it
};

class LibcameraSource : public FrameSource {
public:
    explicit LibcameraSource(const LibcameraConfig& config);
    ~LibcameraSource() override;
    LibcameraSource(const LibcameraSource&) = delete;
    LibcameraSource& operator=(const LibcameraSource&) = delete;

    std::string describe() const override;
    bool live() const override { return true; }
    kpn::Status start() override;
    ReadResult read(int timeoutMs) override;
    void stop() override;
    bool absent() const override { return absent_; }

    uint64_t droppedInMailbox() const;

private:
    struct Mapped {
        void* base = nullptr;
        std::size_t length = 0;
        std::size_t offset = 0;
    };

    void onRequestCompleted(libcamera::Request* request);
    void onCameraRemoved(std::shared_ptr<libcamera::Camera> camera);
    void teardown();

    LibcameraConfig config_;
    std::unique_ptr<libcamera::CameraManager> manager_;
    std::shared_ptr<libcamera::Camera> camera_;
    std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
    std::vector<std::unique_ptr<libcamera::Request>> requests_;
    std::map<const libcamera::FrameBuffer*, Mapped> mapped_;
    libcamera::Stream* stream_ = nullptr;
    int width_ = 0, height_ = 0, stride_ = 0;
    std::string format_;
    bool running_ = false;
    bool absent_ = false;

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    bool hasFrame_ = false;
    bool removed_ = false;
    Frame mailbox_;
    uint64_t dropped_ = 0;
    uint64_t sequence_ = 0;
};

}  // namespace slamd
