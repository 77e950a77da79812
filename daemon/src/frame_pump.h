#pragma once
// The capture thread: reads a FrameSource and feeds the backend. For a live
// source the newest frame waits in a NewestFrameSlot while the backend is
// busy and older ones are dropped and counted; a non-live source (fast
// replay) waits for the backend instead and loses nothing. The thread is
// started by start(), never by the constructor, and joined by stop().
// eventFd() becomes readable when the source ends or changes state, so the
// daemon's event loop can react without polling. stats() is thread-safe.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "frame_source.h"
#include "kpn/result.h"
#include "slam_backend.h"

namespace slamd {

struct PumpStats {
    uint64_t captured = 0;
    uint64_t submitted = 0;
    uint64_t dropped = 0;
    uint64_t disconnects = 0;    // cameras lost after they delivered frames
    std::string state = "idle";  // "streaming", "disconnected: ...", "ended", "stopped"
    bool ended = false;
    double lastTimestamp = 0.0;
};

class FramePump {
public:
    // Both borrowed; they must outlive the pump.
    FramePump(FrameSource& source, SlamBackend& backend);
    ~FramePump();
    FramePump(const FramePump&) = delete;
    FramePump& operator=(const FramePump&) = delete;

    kpn::Status start();
    // Stops reading, joins the thread, stops the source. Idempotent.
    void stop();

    PumpStats stats() const;
    int eventFd() const { return eventFd_; }
    // Consumes the eventfd's counter (call when it polled readable).
    void clearEvent();

private:
    void run();
    void setState(const std::string& state, bool ended);

    FrameSource& source_;
    SlamBackend& backend_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    int eventFd_ = -1;
    mutable std::mutex mutex_;
    PumpStats stats_;
};

}  // namespace slamd
