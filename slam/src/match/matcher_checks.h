#pragma once
// Argument checks shared by the matchers. A mismatch is a caller's bug; it is
// logged once per call with the function's name and what did not match.

#include <algorithm>
#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "kpn/log.h"
#include "slam/match/descriptor.h"

namespace slam::detail {

inline bool validFeatures(const char* where, const std::vector<cv::KeyPoint>& kps,
                          const cv::Mat& desc) {
    if (kps.empty() && desc.empty()) return true;
    if (desc.type() != CV_8U || desc.cols != kDescriptorBytes ||
        static_cast<size_t>(desc.rows) != kps.size()) {
        KPN_LOG_ERROR("match") << where << ": expected " << kps.size()
                               << " descriptor rows of 32 CV_8U, got " << desc.rows << " x "
                               << desc.cols << " of type " << desc.type();
        return false;
    }
    return true;
}

inline bool validMask(const char* where, const char* name, const std::vector<char>& mask,
                      size_t n) {
    if (mask.empty() || mask.size() == n) return true;
    KPN_LOG_ERROR("match") << where << ": " << name << " has " << mask.size()
                           << " entries, expected 0 or " << n;
    return false;
}

inline float levelValue(const std::vector<float>* perLevel, int level) {
    if (perLevel == nullptr || perLevel->empty()) return 1.0f;
    const size_t l = static_cast<size_t>(std::max(0, level));
    return (*perLevel)[std::min(l, perLevel->size() - 1)];
}

}  // namespace slam::detail
