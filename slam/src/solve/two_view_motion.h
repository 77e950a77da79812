#pragma once
// Private to two_view.cpp: relative-motion hypotheses from H or E and their
// cheirality/reprojection check by triangulation. Reentrant.

#include <vector>

#include <Eigen/Core>

namespace slam::detail {

struct MotionHypothesis {
    Eigen::Matrix3d R21;
    Eigen::Vector3d t21;  // unit norm
};

// Faugeras-Lustman SVD decomposition of A = K^-1 H21 K: eight (R, t)
// hypotheses, or none when two singular values coincide (pure rotation or
// a degenerate H), in which case the motion is not recoverable from H.
std::vector<MotionHypothesis> decomposeHomography(const Eigen::Matrix3d& H21,
                                                  const Eigen::Matrix3d& K);

// The four (R, +-t) solutions of E21 = [t]x R.
std::vector<MotionHypothesis> decomposeEssential(const Eigen::Matrix3d& E21);

struct MotionCheck {
    int nGood = 0;             // inliers consistent with the motion (including far points)
    double parallaxDeg = 0.0;  // robust parallax of the consistent points
    std::vector<Eigen::Vector3d> points;  // per matched pair, frame-1 coordinates
    std::vector<char> triangulated;       // per matched pair: consistent and with parallax
};

// Triangulates every inlier pair for the motion (R21, t21), keeping those in
// front of both cameras (points with almost no parallax may be behind: their
// depth is meaningless) and reprojecting within th2 pixels^2 in both views.
MotionCheck checkMotion(const MotionHypothesis& motion, const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, const std::vector<char>& inliers,
                        const Eigen::Matrix3d& K, double th2);

}  // namespace slam::detail
