#pragma once
// Where frames come from: a V4L2 camera, a libcamera camera, or a recorded
// sequence. One interface so the daemon does not care which. A source is
// driven by one thread (the capture thread); start/stop/read are not to be
// called concurrently.

#include <string>

#include "frame.h"
#include "kpn/result.h"

namespace slamd {

enum class ReadStatus {
    Frame,         // `frame` holds a new image
    Timeout,       // nothing within the timeout; call again
    Disconnected,  // device gone (ReacquiringSource then restarts it until it is back)
    EndOfStream,   // a finite source has delivered everything
};

struct ReadResult {
    ReadStatus status = ReadStatus::Timeout;
    Frame frame;
    std::string detail;  // why, for Disconnected
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    virtual std::string describe() const = 0;
    // Live sources produce frames whether or not anyone keeps up; the daemon
    // then keeps only the newest. A non-live source waits for the consumer.
    virtual bool live() const = 0;
    virtual kpn::Status start() = 0;
    virtual ReadResult read(int timeoutMs) = 0;
    virtual void stop() = 0;
    // After a failed start(): whether it failed only because the camera is
    // not there (yet), which waiting can fix, rather than for a reason that
    // will not go away by itself (not a camera, no usable format, in use).
    virtual bool absent() const { return false; }
};

}  // namespace slamd
