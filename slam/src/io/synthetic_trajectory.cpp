#include "slam/io/synthetic_trajectory.h"

#include <cmath>

namespace slam {

double SyntheticTrajectory::phase(double t) const {
    const double w = 2.0 * M_PI / p_.period;
    // Starts at the ellipse's -y vertex, flying +x, at a speed well above
    // zero, so monocular initialisation has translation from frame 0.
    return -M_PI / 2 + w * t + p_.speedVariation * std::sin(w * t);
}

Eigen::Vector3d SyntheticTrajectory::position(double t) const {
    const double f = phase(t);
    return {p_.centre.x() + p_.radiusX * std::cos(f), p_.centre.y() + p_.radiusY * std::sin(f),
            p_.height + p_.heightBob * std::sin(2.0 * f)};
}

SE3 SyntheticTrajectory::Twc(double t) const {
    const double f = phase(t);
    const double heading = std::atan2(p_.radiusY * std::cos(f), -p_.radiusX * std::sin(f));
    const double yaw = heading + p_.yawOffset + p_.yawSwing * std::sin(f);
    const double pitch = p_.pitch + p_.pitchSwing * std::sin(3.0 * f + 0.5);
    const double roll = p_.rollSwing * std::sin(2.0 * f + 1.0);
    // Level camera looking along `yaw`: x right, y down (world -z), z forward.
    Eigen::Matrix3d level;
    level.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0.0);
    level.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
    level.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    // Pitch about the camera's x (positive tilts z up), then roll about z.
    const Eigen::Matrix3d R =
        level * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() *
        Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return SE3(R, position(t));
}

}  // namespace slam
