#pragma once
// A procedurally painted gray texture for one planar surface of a synthetic
// scene, stored as a mip pyramid and sampled in metres. The painting is made
// for ORB: rectangles, blobs and checker patches of varied gray over smoothed
// noise, at sizes from about 1.5 cm to 40 cm, so corners exist at every
// pyramid scale. Immutable after creation, safe to sample from many threads.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace slam::detail {

class ProceduralTexture {
public:
    // A widthM x heightM surface with square texels of `texel` metres.
    static ProceduralTexture paint(double widthM, double heightM, double texel, uint64_t seed);

    // Intensity (0..255) at (u, v) metres from the surface's corner, filtered
    // for a sample footprint of `footprint` metres (trilinear mip lookup).
    float sample(float u, float v, float footprint) const;

    double texel() const { return texel_; }
    const cv::Mat& level(size_t i) const { return levels_[i]; }

private:
    float bilinear(size_t level, float x, float y) const;

    std::vector<cv::Mat> levels_;  // CV_8UC1, level 0 full resolution
    std::vector<float> scales_;    // texels per metre of each level
    float invTexel_ = 0.0f;
    double texel_ = 0.0;
};

}  // namespace slam::detail
