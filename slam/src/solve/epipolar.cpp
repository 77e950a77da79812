#include "slam/solve/epipolar.h"

#include <limits>

namespace slam {

Eigen::Matrix3d fundamentalFromPoses(const SE3& T1w, const SE3& T2w, const Eigen::Matrix3d& K1,
                                     const Eigen::Matrix3d& K2) {
    // x1 = R12 x2 + t12 in camera coordinates, so the essential matrix
    // E12 = [t12]x R12 satisfies n1^T E12 n2 = 0 for normalised rays.
    const SE3 T12 = T1w * T2w.inverse();
    const Eigen::Matrix3d E12 = skew(T12.translation()) * T12.rotationMatrix();
    return K1.inverse().transpose() * E12 * K2.inverse();
}

double epipolarDistance2(const Eigen::Matrix3d& F12, const Eigen::Vector2d& x1,
                         const Eigen::Vector2d& x2) {
    const Eigen::Vector3d line = F12.transpose() * x1.homogeneous();  // l2 = F12^T x1
    const double den = line.x() * line.x() + line.y() * line.y();
    if (den <= 0) return std::numeric_limits<double>::infinity();
    const double num = line.dot(x2.homogeneous());
    return num * num / den;
}

bool epipoleInView2(const SE3& T1w, const SE3& T2w, const Eigen::Matrix3d& K2,
                    Eigen::Vector2d& epipole) {
    const Eigen::Vector3d c1In2 = T2w * T1w.centre();
    if (!(c1In2.z() > 0)) return false;
    const Eigen::Vector3d e = K2 * (c1In2 / c1In2.z());
    epipole = e.head<2>();
    return true;
}

}  // namespace slam
