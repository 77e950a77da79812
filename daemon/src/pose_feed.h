#pragma once
// Every processed frame's outcome for the control socket's pose stream
// (docs/protocol.md, `poses`): the backend pushes from its own thread, in
// frame order; the event loop drains when eventFd() polls readable and
// hands the events to the subscribed clients. Bounded: when the loop falls
// more than `capacity` frames behind, the oldest are dropped and counted.
// Thread-safe.

#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slam/geometry/se3.h"

namespace slamd {

struct PoseEvent {
    uint64_t frameId = 0;       // the backend's frame index
    double timestamp = 0.0;     // the frame's capture time, seconds
    std::string tracking;       // tracking state after this frame
    std::optional<slam::SE3> Twc;  // none: tracking did not place the frame
    uint32_t resetCounter = 0;  // as PoseSample::resetCounter
};

// {"frame_id":..,"timestamp":..,"tracking":..,"reset_counter":..,
//  "pose":{"frame":"Twc","t":[..],"q_wxyz":[..]} or null}
nlohmann::json toJson(const PoseEvent& e);

class PoseFeed {
public:
    explicit PoseFeed(std::size_t capacity = 1024);
    ~PoseFeed();
    PoseFeed(const PoseFeed&) = delete;
    PoseFeed& operator=(const PoseFeed&) = delete;

    // -1 when eventfd() failed: the stream then delivers nothing.
    int eventFd() const { return eventFd_; }
    void push(PoseEvent e);
    // The events since the last call, oldest first, and clears eventFd().
    std::vector<PoseEvent> drain();
    uint64_t dropped() const;

private:
    const std::size_t capacity_;
    int eventFd_ = -1;
    mutable std::mutex mutex_;
    std::deque<PoseEvent> queue_;
    uint64_t dropped_ = 0;
};

}  // namespace slamd
