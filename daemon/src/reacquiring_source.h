#pragma once
// Puts a camera that vanished back in service, the same way for V4L2 and
// libcamera: when the camera reports Disconnected (unplugged, its driver
// reset) it is stopped, which releases its buffers, and started again every
// `retryMs` until it streams. A camera absent when the daemon starts
// (FrameSource::absent() after a failed start) is waited for in the same way;
// any other start failure (not a camera, no usable format, in use) is the
// error of start(). Once the camera has streamed, every failed restart is
// retried: a camera coming back can be busy for a moment. The SLAM backend
// and its map are not involved: reads return Disconnected, with why, until
// the camera is back, and the frame pump shows that as the capture state.
// Bound to the capture thread, like the source it owns.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "frame_source.h"

namespace slamd {

class ReacquiringSource : public FrameSource {
public:
    ReacquiringSource(std::unique_ptr<FrameSource> camera, int retryMs);
    ~ReacquiringSource() override;
    ReacquiringSource(const ReacquiringSource&) = delete;
    ReacquiringSource& operator=(const ReacquiringSource&) = delete;

    std::string describe() const override { return camera_->describe(); }
    bool live() const override { return camera_->live(); }
    kpn::Status start() override;
    // While the camera is away, waits at most timeoutMs for the next try and
    // returns Disconnected with the latest why (how it was lost, or why the
    // last try failed), or Timeout with detail "reconnected" once a try
    // brought it back.
    ReadResult read(int timeoutMs) override;
    void stop() override;

    // Times the camera was lost while streaming.
    uint64_t disconnects() const { return disconnects_; }
    FrameSource& camera() { return *camera_; }

private:
    ReadResult retry(int timeoutMs);
    void scheduleRetry();

    std::unique_ptr<FrameSource> camera_;
    std::chrono::milliseconds retry_;
    bool started_ = false;
    bool streaming_ = false;
    std::chrono::steady_clock::time_point nextTry_{};
    std::string problem_;
    uint64_t disconnects_ = 0;
};

}  // namespace slamd
