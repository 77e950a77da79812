#pragma once
// Shared helpers of the vocab tests: procedural images, ORB descriptors, a
// known homography warp, and the shipped vocabulary's path.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace slam::testing {

struct OrbFeatures {
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;  // N x 32 CV_8U
};

// A procedural 640 x 480 image (the generator slam-vocab trains on).
cv::Mat syntheticImage(std::uint64_t seed, int width = 640, int height = 480);

OrbFeatures orbFeatures(const cv::Mat& gray, int features = 1000);

// A mild perspective warp (a few degrees of rotation, ~5% scale, a shear and
// a shift); returns the 3x3 CV_64F homography from `image` to the result.
cv::Mat mildHomography(int width, int height);
cv::Mat warp(const cv::Mat& image, const cv::Mat& homography);

// config/vocab/orb_vocab.kvoc in the source tree.
std::string shippedVocabularyPath();

// A scratch file path unique to the running test.
std::string scratchPath(const std::string& name);

}  // namespace slam::testing
