#pragma once
// Motion-only bundle adjustment of one camera pose against fixed map points
// (tracking, every frame). Ceres, one thread, deterministic. Reentrant.

#include <vector>

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

struct PoseObservation {
    Eigen::Vector3d Xw;  // map point, world frame
    Eigen::Vector2d uv;  // undistorted keypoint, pixels
    double invSigma2;    // 1 / sigma^2 of the keypoint's pyramid level
};

// Refines Tcw in four rounds of 10 Levenberg-Marquardt iterations (Huber
// loss, delta sqrt(5.991)). After each round every observation is classified
// afresh: chi2 > 5.991 or behind the camera is an outlier, excluded from the
// next round and re-included if it becomes consistent again. The last round
// drops the robust kernel. `outlier` is in/out: its incoming values are the
// initial classification (resized with inliers if its size differs).
// Returns the number of inliers; with fewer than 3 observations it returns
// 0 and leaves Tcw unchanged. K must be skew-free.
int optimizePose(SE3& Tcw, const std::vector<PoseObservation>& obs, const Eigen::Matrix3d& K,
                 std::vector<char>& outlier);

}  // namespace slam
