#pragma once
// One captured image as it travels from a FrameSource to the SLAM backend.
// Plain value type; cv::Mat shares its pixels by reference count, so copies
// are cheap and a Frame may be handed between threads.

#include <cstdint>

#include <opencv2/core.hpp>

namespace slamd {

struct Frame {
    double timestamp = 0.0;  // seconds; driver/sensor time for live sources
    uint64_t sequence = 0;   // per-source counter, gaps mean the source skipped
    cv::Mat gray;            // CV_8UC1
};

}  // namespace slamd
