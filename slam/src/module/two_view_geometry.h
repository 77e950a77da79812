#pragma once
// Small two-view helpers used by local mapping (private to module/).

#include <optional>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "slam/geometry/se3.h"

namespace slam {

// F such that x2^T F x1 = 0 for pixels x1 in camera 1 and x2 in camera 2.
inline Eigen::Matrix3d fundamental21(const SE3& T1w, const SE3& T2w, const Eigen::Matrix3d& K) {
    const SE3 T21 = T2w * T1w.inverse();
    const Eigen::Matrix3d E = skew(T21.translation()) * T21.rotationMatrix();
    const Eigen::Matrix3d Kinv = K.inverse();
    return Kinv.transpose() * E * Kinv;
}

// Linear triangulation from normalised image coordinates (z = 1 rays).
inline std::optional<Eigen::Vector3d> triangulateNormalised(const SE3& T1w, const SE3& T2w,
                                                            const Eigen::Vector2d& x1, const Eigen::Vector2d& x2) {
    Eigen::Matrix<double, 3, 4> P1, P2;
    P1 << T1w.rotationMatrix(), T1w.translation();
    P2 << T2w.rotationMatrix(), T2w.translation();
    Eigen::Matrix4d A;
    A.row(0) = x1.x() * P1.row(2) - P1.row(0);
    A.row(1) = x1.y() * P1.row(2) - P1.row(1);
    A.row(2) = x2.x() * P2.row(2) - P2.row(0);
    A.row(3) = x2.y() * P2.row(2) - P2.row(1);
    Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
    const Eigen::Vector4d X = svd.matrixV().col(3);
    if (std::abs(X(3)) < 1e-12) return std::nullopt;
    const Eigen::Vector3d p = X.head<3>() / X(3);
    if (!p.allFinite()) return std::nullopt;
    return p;
}

}  // namespace slam
