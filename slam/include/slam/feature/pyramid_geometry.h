#pragma once
// Where the pixels of an ORB pyramid level lie in the image. The extractor
// places its keypoints so; the map file moves the keypoints of files written
// before it did (at x * scaleFactor^l, as ORB-SLAM2 places them) there.

#include <cmath>

namespace slam {

// Width or height of the level whose scale is 1 / invScale: the image's,
// scaled and rounded (the pyramid resizes each level to this).
inline int pyramidLevelExtent(int imageExtent, float invScale) {
    return static_cast<int>(std::lround(static_cast<float>(imageExtent) * invScale));
}

// Image coordinate of level coordinate x along an axis the image has
// imageExtent pixels of and the level levelExtent: cv::resize puts the
// centre of level pixel x over (x + 0.5) * W0 / Wl - 0.5 of the level above,
// and so of the image, with pixel centres at integers as in the camera
// model.
inline float pyramidLevelToImage(float x, int imageExtent, int levelExtent) {
    const float toImage = static_cast<float>(imageExtent) / static_cast<float>(levelExtent);
    return (x + 0.5f) * toImage - 0.5f;
}

}  // namespace slam
