#pragma once
// Rigid and similarity transforms. Convention throughout slam/: T_ab maps
// coordinates in frame b to frame a (x_a = T_ab * x_b); a camera pose is Tcw
// (world -> camera), as in ORB-SLAM. Plain value types, thread-compatible.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace slam {

class SE3 {
public:
    SE3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()) {}
    SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}
    SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}
    static SE3 identity() { return {}; }
    static SE3 fromMatrix(const Eigen::Matrix4d& T) {
        return {Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>())};
    }

    const Eigen::Quaterniond& rotation() const { return q_; }
    Eigen::Matrix3d rotationMatrix() const { return q_.toRotationMatrix(); }
    const Eigen::Vector3d& translation() const { return t_; }
    Eigen::Vector3d& translation() { return t_; }
    void setRotation(const Eigen::Quaterniond& q) { q_ = q.normalized(); }

    Eigen::Matrix4d matrix() const {
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        T.topLeftCorner<3, 3>() = rotationMatrix();
        T.topRightCorner<3, 1>() = t_;
        return T;
    }
    SE3 inverse() const {
        Eigen::Quaterniond qi = q_.conjugate();
        return {qi, -(qi * t_)};
    }
    SE3 operator*(const SE3& o) const { return {q_ * o.q_, q_ * o.t_ + t_}; }
    Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

    // Camera centre in world coordinates for a pose Tcw.
    Eigen::Vector3d centre() const { return -(q_.conjugate() * t_); }

    // Exponential map of the twist [omega; v] (rotation first).
    static SE3 exp(const Eigen::Matrix<double, 6, 1>& xi);
    Eigen::Matrix<double, 6, 1> log() const;

private:
    Eigen::Quaterniond q_;
    Eigen::Vector3d t_;
};

// x_a = s * R * x_b + t. Used for monocular loop closing (scale drift).
class Sim3 {
public:
    Sim3() : q_(Eigen::Quaterniond::Identity()), t_(Eigen::Vector3d::Zero()), s_(1.0) {}
    Sim3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t, double s) : q_(q.normalized()), t_(t), s_(s) {}
    explicit Sim3(const SE3& T) : q_(T.rotation()), t_(T.translation()), s_(1.0) {}

    const Eigen::Quaterniond& rotation() const { return q_; }
    const Eigen::Vector3d& translation() const { return t_; }
    double scale() const { return s_; }

    Sim3 inverse() const {
        Eigen::Quaterniond qi = q_.conjugate();
        return {qi, -(qi * t_) / s_, 1.0 / s_};
    }
    Sim3 operator*(const Sim3& o) const { return {q_ * o.q_, s_ * (q_ * o.t_) + t_, s_ * o.s_}; }
    Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return s_ * (q_ * p) + t_; }

    // Drops the scale: the rigid part with translation divided by s, i.e. the
    // camera pose a Sim3 Scw corresponds to.
    SE3 toSE3() const { return {q_, t_ / s_}; }

private:
    Eigen::Quaterniond q_;
    Eigen::Vector3d t_;
    double s_;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace slam
