#pragma once
// A trajectory is a time-ordered list of camera-to-world poses Twc, the form
// TUM files and ground truth store. (Inside the SLAM a pose is Tcw; convert
// with SE3::inverse() at this boundary.) Plain value types, thread-compatible.

#include <cstdint>
#include <vector>

#include "slam/geometry/se3.h"

namespace slam {

struct StampedPose {
    double timestamp = 0.0;  // seconds
    SE3 Twc;                 // camera (or body) -> world
};

using Trajectory = std::vector<StampedPose>;

// Nanoseconds to seconds, rounded once: whole seconds and the fraction are
// converted separately, so the result is the double nearest the stamp
// (for EuRoC's ~1.4e9 s, doubles lie 0.24 us apart; exact ns stay available
// through Sequence::timestampNs).
inline double nanosecondsToSeconds(int64_t ns) {
    return static_cast<double>(ns / 1'000'000'000) + static_cast<double>(ns % 1'000'000'000) * 1e-9;
}

}  // namespace slam
