#pragma once
// Monocular map initialisation from two views (Mur-Artal et al. 2015, IV):
// a homography and a fundamental matrix are searched in parallel by RANSAC
// over the same minimal sets, the model is chosen by the ratio of their
// scores, and the relative motion is recovered only when one hypothesis is
// clearly the best and the scene has enough parallax. Otherwise (pure
// rotation, too few matches, ambiguous solutions) it returns nullopt and the
// caller waits for a better second frame.
//
// Reentrant. Deterministic: the minimal sets come from a PRNG seeded with
// params.seed and the two model threads share only const data.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "slam/geometry/se3.h"

namespace slam {

struct TwoViewParams {
    double sigma = 1.0;    // keypoint noise (pixels) for the chi-square tests
    int iterations = 200;  // RANSAC minimal sets
    double minParallaxDeg = 1.0;
    int minTriangulated = 50;
    uint64_t seed = 0;
};

struct TwoViewResult {
    SE3 T21;                              // frame 1 -> frame 2, |t| = 1
    std::vector<Eigen::Vector3d> points;  // frame-1 coordinates, indexed by frame-1 feature
    std::vector<char> triangulated;       // per frame-1 feature: points[i] is valid
    bool usedHomography = false;
    double scoreH = 0.0, scoreF = 0.0;
    int nGood = 0;             // number of triangulated points
    double parallaxDeg = 0.0;  // robust parallax of the reconstruction
};

// The model-selection step alone (both RANSAC searches and the score
// ratio), for diagnostics and for tests: the choice is made even when the
// subsequent reconstruction fails.
struct TwoViewModelChoice {
    bool usedHomography = false;
    double scoreH = 0.0, scoreF = 0.0;
    int inliersH = 0, inliersF = 0;
};
std::optional<TwoViewModelChoice> selectTwoViewModel(const std::vector<cv::Point2f>& undistKps1,
                                                     const std::vector<cv::Point2f>& undistKps2,
                                                     const std::vector<int>& matches12,
                                                     const TwoViewParams& params);

// undistKps1/2: undistorted pixel positions of the features of each frame;
// matches12[i] is the frame-2 feature matched to frame-1 feature i, or -1.
std::optional<TwoViewResult> reconstructTwoView(const std::vector<cv::Point2f>& undistKps1,
                                                const std::vector<cv::Point2f>& undistKps2,
                                                const std::vector<int>& matches12,
                                                const Eigen::Matrix3d& K,
                                                const TwoViewParams& params);

}  // namespace slam
