#pragma once
// Camera pose from 3D-2D correspondences with outliers, for relocalisation.
// RANSAC over minimal 4-point sets solved by OpenCV's AP3P, then
// Levenberg-Marquardt refinement (cv::solvePnPRefineLM) on the inliers. The RANSAC loop is our own
// (not cv::solvePnPRansac) so that the seed actually chooses the sets and the
// result is a pure function of the inputs. Reentrant.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

struct PnpResult {
    SE3 Tcw;
    std::vector<int> inliers;  // indices into the input correspondences, ascending
};

// world[i] projects to undistPx[i] (undistorted pixels). Iterations are
// capped by `iterations` and cut early once `confidence` (e.g. 0.99) of
// having drawn an all-inlier set is reached. Returns nullopt for fewer than
// 4 correspondences, mismatched sizes, or when no set yields at least 4
// inliers within reprojThresholdPx.
std::optional<PnpResult> solvePnpRansac(const std::vector<Eigen::Vector3d>& world,
                                        const std::vector<Eigen::Vector2d>& undistPx,
                                        const Eigen::Matrix3d& K, double reprojThresholdPx,
                                        int iterations, double confidence, uint64_t seed);

}  // namespace slam
