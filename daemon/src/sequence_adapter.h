#pragma once
// The few functions of a recorded sequence the replay needs, as plain
// callables, so the replay does not depend on who provides the frames
// (slam::Sequence via openReplaySequence(), or a test's in-memory images).

#include <cstddef>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slamd {

struct SequenceAdapter {
    std::string name;
    std::size_t size = 0;
    double fps = 20.0;  // nominal camera rate, for status only
    std::function<double(std::size_t)> timestamp;
    std::function<kpn::Result<cv::Mat>(std::size_t)> image;
};

// Opens a sequence by path with slam::openSequence: an EuRoC/ASL folder, a
// KITTI odometry folder or "synthetic:<scene>[?seed=N]".
kpn::Result<SequenceAdapter> openReplaySequence(const std::string& path);

}  // namespace slamd
