#include "frame_pump.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <chrono>

#include "kpn/log.h"
#include "newest_frame_slot.h"

namespace slamd {

FramePump::FramePump(FrameSource& source, SlamBackend& backend)
    : source_(source), backend_(backend), eventFd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}

FramePump::~FramePump() {
    stop();
    if (eventFd_ >= 0) ::close(eventFd_);
}

kpn::Status FramePump::start() {
    if (eventFd_ < 0) return kpn::Error("capture: eventfd() failed");
    if (auto st = source_.start(); !st) return st;
    stop_ = false;
    setState("streaming", false);
    thread_ = std::thread(&FramePump::run, this);
    return {};
}

void FramePump::stop() {
    stop_ = true;
    if (thread_.joinable()) {
        thread_.join();
        source_.stop();
        setState("stopped", stats().ended);
    }
}

PumpStats FramePump::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
}

void FramePump::clearEvent() {
    uint64_t v = 0;
    (void)!::read(eventFd_, &v, sizeof v);
}

void FramePump::setState(const std::string& state, bool ended) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stats_.state == state && stats_.ended == ended) return;
        stats_.state = state;
        stats_.ended = ended;
    }
    const uint64_t one = 1;
    (void)!::write(eventFd_, &one, sizeof one);
}

void FramePump::run() {
    NewestFrameSlot slot;
    const bool live = source_.live();
    // A loss counts once, and only of a camera that delivered frames: one
    // not there yet at start is waited for, not lost.
    bool streamed = false;
    while (!stop_) {
        if (!slot.empty()) {
            if (backend_.trySubmit(slot.peek())) {
                slot.clear();
                std::lock_guard<std::mutex> lock(mutex_);
                ++stats_.submitted;
            } else if (!live) {
                // Fast replay: wait for the pipeline rather than drop.
                std::this_thread::sleep_for(std::chrono::microseconds(500));
                continue;
            }
        }
        // While a frame waits, read with a short timeout so it is retried soon.
        const ReadResult r = source_.read(slot.empty() ? 100 : 2);
        switch (r.status) {
            case ReadStatus::Frame: {
                streamed = true;
                const bool dropped = slot.offer(r.frame);
                std::lock_guard<std::mutex> lock(mutex_);
                ++stats_.captured;
                if (dropped) ++stats_.dropped;
                stats_.lastTimestamp = r.frame.timestamp;
                break;
            }
            case ReadStatus::Timeout:
                if (r.detail == "reconnected") setState("streaming", false);
                break;
            case ReadStatus::Disconnected: {
                if (streamed) {
                    streamed = false;
                    std::lock_guard<std::mutex> lock(mutex_);
                    ++stats_.disconnects;
                }
                setState("disconnected: " + r.detail, false);  // the latest why; unchanged ones are not signalled
                break;
            }
            case ReadStatus::EndOfStream:
                // Hand over the last frame before reporting the end.
                while (!slot.empty() && !stop_) {
                    if (backend_.trySubmit(slot.peek())) {
                        slot.clear();
                        std::lock_guard<std::mutex> lock(mutex_);
                        ++stats_.submitted;
                    } else {
                        std::this_thread::sleep_for(std::chrono::microseconds(500));
                    }
                }
                KPN_LOG_INFO("capture") << source_.describe() << ": end of stream";
                setState("ended", true);
                return;
        }
    }
    if (!slot.empty()) {
        slot.dropPending();
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.dropped;
    }
}

}  // namespace slamd
