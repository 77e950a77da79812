#pragma once
// BoW-guided descriptor matching: features of two images are compared only
// when their feature vectors put them under the same vocabulary node, which
// replaces the all-pairs search of frame-keyframe and keyframe-keyframe
// matching. A match needs Hamming distance <= maxDistance and best < ratio *
// second best (within the node); each feature is matched at most once, the
// closer pair winning. Given keypoint angles, ORB-SLAM2's rotation
// consistency check then keeps only matches whose angle change falls in the
// three most common bins of a 30-bin histogram (a rigid view change rotates
// every feature alike; wrong matches scatter). Stateless apart from its
// parameters: reentrant and thread-safe.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/vocab/feature_vector.h"

namespace slam {

struct BowMatchParams {
    int maxDistance = 50;      // ORB-SLAM2's TH_LOW
    double ratio = 0.75;       // best / second best
    int orientationBins = 30;  // histogram of angle changes, when angles are given
};

struct DescriptorMatch {
    int index1 = -1;   // row in the first descriptor matrix
    int index2 = -1;   // row in the second
    int distance = 0;  // Hamming
    bool operator==(const DescriptorMatch&) const = default;
};

class BowMatcher {
public:
    explicit BowMatcher(const BowMatchParams& params = {});

    // Descriptors: N x 32 CV_8U; feature vectors from the same vocabulary at
    // the same level. mask1/mask2, when not empty, have one entry per row and
    // exclude rows whose entry is 0 (e.g. features without a map point).
    // angles1/angles2 (keypoint angles in degrees, one per row), when both are
    // given, enable the rotation consistency check.
    // Returns matches sorted by index1. Throws std::invalid_argument on a bad
    // descriptor layout, a mask or angle list of the wrong length, or an index
    // outside the matrix (caller bugs).
    std::vector<DescriptorMatch> match(const FeatureVector& features1, const cv::Mat& descriptors1,
                                       const FeatureVector& features2, const cv::Mat& descriptors2,
                                       const std::vector<std::uint8_t>& mask1 = {},
                                       const std::vector<std::uint8_t>& mask2 = {},
                                       const std::vector<float>& angles1 = {},
                                       const std::vector<float>& angles2 = {}) const;

    const BowMatchParams& params() const { return params_; }

private:
    BowMatchParams params_;
};

}  // namespace slam
