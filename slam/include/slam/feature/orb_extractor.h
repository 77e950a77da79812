#pragma once
// ORB features as ORB-SLAM2 extracts them (Mur-Artal et al., T-RO 2015):
// a scale pyramid, FAST corners on a grid of ~30 px cells (iniThFAST, and
// minThFAST in cells where nothing is found), a quadtree that spreads each
// level's quota of corners over the image keeping the strongest one per node,
// intensity-centroid orientation and rotated BRIEF descriptors computed on the
// Gaussian-blurred level image.
//
// Thread-safety: immutable after construction; extract() is const, keeps all
// scratch data local and may be called concurrently on different images.
// Results are deterministic (bit-identical for the same image and params).

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/feature/orb_params.h"

namespace slam {

class OrbDescriptor;

class OrbExtractor {
public:
    // Pixels kept free at each level's border so that the orientation patch
    // and the rotated sampling pattern (radius 15) stay inside the image.
    static constexpr int kEdge = 16;
    static constexpr int kPatchSize = 31;
    static constexpr int kCellSize = 30;
    static constexpr int kDescriptorBytes = 32;

    // Out-of-range parameters (nFeatures < 1, scaleFactor <= 1, nLevels < 1,
    // thresholds outside 1..254 or minThFAST > iniThFAST) are programming
    // errors here: params come validated from the config loader. They are
    // clamped to the nearest valid value and logged once.
    explicit OrbExtractor(const OrbParams& params);
    ~OrbExtractor();
    OrbExtractor(const OrbExtractor&) = delete;
    OrbExtractor& operator=(const OrbExtractor&) = delete;
    OrbExtractor(OrbExtractor&&) noexcept;
    OrbExtractor& operator=(OrbExtractor&&) noexcept;

    // gray: CV_8UC1. keypoints come out at level-0 pixel coordinates (on the
    // distorted image), ordered by level then raster order, with
    // kp.octave = level, kp.angle in degrees [0, 360), kp.size = 31 * scale,
    // kp.response = FAST score. descriptors: N x 32 CV_8U, row i for
    // keypoints[i]. An empty or non-8-bit image gives no features.
    void extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints,
                 cv::Mat& descriptors) const;

    const std::vector<float>& scaleFactors() const { return scale_; }  // level 0 = 1
    const std::vector<float>& invScaleFactors() const { return invScale_; }
    const std::vector<float>& levelSigma2() const { return sigma2_; }  // scale^2
    const std::vector<float>& invLevelSigma2() const { return invSigma2_; }
    // How many features each level aims for (geometric in 1/scaleFactor).
    const std::vector<int>& featuresPerLevel() const { return perLevel_; }
    int levels() const { return params_.nLevels; }
    float scaleFactor() const { return params_.scaleFactor; }
    const OrbParams& params() const { return params_; }

private:
    void buildPyramid(const cv::Mat& gray, std::vector<cv::Mat>& pyramid) const;

    OrbParams params_;
    std::vector<float> scale_, invScale_, sigma2_, invSigma2_;
    std::vector<int> perLevel_;
    std::unique_ptr<const OrbDescriptor> descriptor_;
};

}  // namespace slam
