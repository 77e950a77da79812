#pragma once
// Every processed frame's outcome for the control socket's pose stream
// (docs/protocol.md, `poses`): the backend pushes from its own thread, in
// frame order; the event loop drains when eventFd() polls readable and
// hands the events to the subscribed clients. Bounded: when the loop falls
// more than `capacity` frames behind, the oldest are dropped, and the next
// drain() logs how many.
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

// One processed frame's outcome, with what a consumer (a flight
// controller's estimator) needs to use its pose: the frame's index and
// capture time, and a counter that moves whenever the map's frame jumps, as
// MAVLink's VISION_POSITION_ESTIMATE.reset_counter expects.
struct PoseEvent {
    uint64_t frameId = 0;    // the backend's frame index, from 0 for the first submitted
    double timestamp = 0.0;  // the frame's capture time (Frame::timestamp), seconds
    std::string tracking;    // tracking state after this frame
    // Camera -> world in map units (monocular: no metric scale); none when
    // tracking did not place the frame.
    std::optional<slam::SE3> Twc;
    // +1 at every map reset (the map starts again in a new frame), loop
    // correction and global adjustment merge (the map moves under the pose).
    uint32_t resetCounter = 0;
};

// {"frame":"Twc","t":[x,y,z],"q_wxyz":[w,x,y,z]}: the pose as status and the
// stream give it.
nlohmann::json toJson(const slam::SE3& Twc);
// {"frame_id":..,"timestamp":..,"tracking":..,"reset_counter":..,
//  "pose": toJson(Twc) or null}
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

private:
    const std::size_t capacity_;
    int eventFd_ = -1;
    mutable std::mutex mutex_;
    std::deque<PoseEvent> queue_;
    uint64_t dropped_ = 0;  // since the last drain()
};

}  // namespace slamd
