#pragma once
// Orientation (intensity centroid, Rosin 1999) and the rotated BRIEF
// descriptor of ORB (Rublee et al., ICCV 2011) for keypoints of one pyramid
// level. Immutable after construction; safe to share between threads.

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "feature/orb_pattern.h"

namespace slam {

class OrbDescriptor {
public:
    static constexpr int kHalfPatch = 15;

    OrbDescriptor();

    // Angle in degrees [0, 360) of the vector from the keypoint to the
    // intensity centroid of the disc of radius 15 around it, in image
    // coordinates (x right, y down). image: CV_8UC1; (x, y) at least 15 px
    // from every border.
    float orientation(const cv::Mat& image, int x, int y) const;

    // 32 bytes into out: bit j of byte i is the test 8 i + j,
    // I(p1) < I(p2) with both points rotated by angleDeg, on the blurred
    // image. (x, y) at least 15 px from every border.
    void describe(const cv::Mat& blurred, int x, int y, float angleDeg, uint8_t* out) const;

    const std::array<BinaryTest, kOrbTests>& pattern() const { return pattern_; }

private:
    std::array<int, kHalfPatch + 1> umax_{};  // half-width of the disc per row offset
    std::array<BinaryTest, kOrbTests> pattern_;
    // The pattern's points as floats, test i at 2 i (first) and 2 i + 1
    // (second), so that rotating them is one vectorised pass.
    alignas(16) std::array<float, 2 * kOrbTests> px_{}, py_{};
};

}  // namespace slam
