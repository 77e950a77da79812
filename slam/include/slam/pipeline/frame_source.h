#pragma once
// Where the LoadImages process takes frames from: a recorded sequence here,
// a live camera in the daemon (which adapts its capture to this interface, so
// slam/ knows nothing of devices). Bound to the LoadImages thread.

#include <cstdint>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slam {

class Sequence;

struct SourceFrame {
    uint64_t index = 0;
    double timestamp = 0;  // seconds
    cv::Mat gray;          // CV_8UC1
};

class FrameSource {
public:
    virtual ~FrameSource() = default;
    // The next frame; nullopt at the end of the stream; an error for a frame
    // that cannot be read (the message names it).
    virtual std::optional<kpn::Result<SourceFrame>> next() = 0;
    // Blocks until next() need not wait for the outside world (the camera's
    // next frame, the pacing clock); LoadImages counts this time as waiting
    // for input, not as work, so a network that keeps up with its camera is
    // not reported as bottlenecked by LoadImages. Optional: next() waits
    // itself when it was not called.
    virtual void awaitNext() {}
};

// Plays a Sequence, optionally paced at its timestamps (camera rate).
std::unique_ptr<FrameSource> makeSequenceSource(const Sequence& sequence, bool paced, size_t maxFrames = 0);

}  // namespace slam
