#pragma once
// Procedural training images for the shipped vocabulary: flat, gradient or
// fractal-noise backgrounds; rectangles, polygons, ellipses, lines and glyphs
// filled flat or with fractal texture; blurred blobs and checkerboards; then
// blur, pixel noise and a random perspective warp. Owning every pixel
// means the shipped vocabulary carries no third-party image licence.
// Deterministic for a seed (own PRNG, OpenCV's deterministic drawing).
// Reentrant; instances are immutable.

#include <cstdint>

#include <opencv2/core.hpp>

namespace slam::tools {

class SyntheticImageGenerator {
public:
    SyntheticImageGenerator(int width, int height);

    // One 8-bit grey image; different seeds give unrelated images.
    cv::Mat generate(std::uint64_t seed) const;

    int width() const { return width_; }
    int height() const { return height_; }

private:
    int width_;
    int height_;
};

}  // namespace slam::tools
