#pragma once
// "Keep the newest, drop older, count the drops": a one-frame holding slot
// between a live camera and a pipeline that may be busy. offer() replaces a
// frame that is still waiting (and counts it as dropped), so the latency a
// frame sees never grows beyond one pipeline step. Thread-compatible.

#include <cstdint>
#include <optional>

#include "frame.h"

namespace slamd {

class NewestFrameSlot {
public:
    // True when an older, never-submitted frame was dropped to make room.
    bool offer(Frame frame) {
        const bool dropped = pending_.has_value();
        if (dropped) ++dropped_;
        pending_ = std::move(frame);
        return dropped;
    }
    bool empty() const { return !pending_.has_value(); }
    const Frame& peek() const { return *pending_; }
    void clear() { pending_.reset(); }
    // Counts the waiting frame as dropped (at shutdown).
    void dropPending() {
        if (pending_) ++dropped_;
        pending_.reset();
    }
    uint64_t dropped() const { return dropped_; }

private:
    std::optional<Frame> pending_;
    uint64_t dropped_ = 0;
};

}  // namespace slamd
