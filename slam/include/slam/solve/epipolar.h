#pragma once
// Epipolar geometry between two posed views, used to search for new matches
// between keyframes before triangulating them. Pure functions, reentrant.

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

// F12 with x1^T F12 x2 = 0 for homogeneous pixels x1 (view 1) and x2
// (view 2) of the same point; poses are world -> camera.
Eigen::Matrix3d fundamentalFromPoses(const SE3& T1w, const SE3& T2w, const Eigen::Matrix3d& K1,
                                     const Eigen::Matrix3d& K2);

// Squared distance (pixels^2) of x2 to the epipolar line x1^T F12 in view 2.
// Infinite for a degenerate line (x1 at the epipole).
double epipolarDistance2(const Eigen::Matrix3d& F12, const Eigen::Vector2d& x1,
                         const Eigen::Vector2d& x2);

// Epipole of camera 1 seen in view 2 (pixels), i.e. K2 * (T21 * c1) / z.
// The caller rejects matches whose view-2 keypoint lies too close to it,
// where the line gives no constraint. z <= 0 (centre behind view 2) is
// reported through the return flag.
bool epipoleInView2(const SE3& T1w, const SE3& T2w, const Eigen::Matrix3d& K2,
                    Eigen::Vector2d& epipole);

}  // namespace slam
