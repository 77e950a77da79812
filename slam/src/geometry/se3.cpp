#include "slam/geometry/se3.h"

#include <cmath>

namespace slam {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

SE3 SE3::exp(const Eigen::Matrix<double, 6, 1>& xi) {
    const Eigen::Vector3d w = xi.head<3>();
    const Eigen::Vector3d v = xi.tail<3>();
    const double theta = w.norm();
    const Eigen::Matrix3d W = skew(w);
    Eigen::Matrix3d V = Eigen::Matrix3d::Identity();
    Eigen::Quaterniond q;
    if (theta < 1e-10) {
        q = Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
        V += 0.5 * W;
    } else {
        q = Eigen::Quaterniond(Eigen::AngleAxisd(theta, w / theta));
        const double t2 = theta * theta;
        V += (1.0 - std::cos(theta)) / t2 * W + (theta - std::sin(theta)) / (t2 * theta) * W * W;
    }
    return {q, V * v};
}

Eigen::Matrix<double, 6, 1> SE3::log() const {
    Eigen::AngleAxisd aa(q_);
    double theta = aa.angle();
    Eigen::Vector3d w = aa.axis() * theta;
    if (theta > M_PI) {
        theta -= 2.0 * M_PI;
        w = aa.axis() * theta;
    }
    const Eigen::Matrix3d W = skew(w);
    Eigen::Matrix3d Vinv = Eigen::Matrix3d::Identity() - 0.5 * W;
    if (std::abs(theta) > 1e-10) {
        const double half = 0.5 * theta;
        Vinv += (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta) * W * W;
    }
    Eigen::Matrix<double, 6, 1> xi;
    xi << w, Vinv * t_;
    return xi;
}

}  // namespace slam
