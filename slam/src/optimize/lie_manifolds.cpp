#include "lie_manifolds.h"

#include <cmath>

namespace slam::detail {

void toParams(const SE3& T, double* p) {
    Eigen::Map<Eigen::Vector4d> q(p);
    Eigen::Map<Eigen::Vector3d> t(p + 4);
    q = T.rotation().coeffs();
    t = T.translation();
}

SE3 se3FromParams(const double* p) {
    return {Eigen::Quaterniond(p[3], p[0], p[1], p[2]), Eigen::Vector3d(p[4], p[5], p[6])};
}

void toParams(const Sim3& S, double* p) {
    Eigen::Map<Eigen::Vector4d> q(p);
    Eigen::Map<Eigen::Vector3d> t(p + 4);
    q = S.rotation().coeffs();
    t = S.translation();
    p[7] = S.scale();
}

Sim3 sim3FromParams(const double* p) {
    return {Eigen::Quaterniond(p[3], p[0], p[1], p[2]), Eigen::Vector3d(p[4], p[5], p[6]), p[7]};
}

Eigen::Quaterniond expRotation(const Eigen::Vector3d& w) {
    const double theta = w.norm();
    if (theta < 1e-10)
        return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
    return Eigen::Quaterniond(Eigen::AngleAxisd(theta, w / theta));
}

namespace {

Eigen::Vector3d logRotation(const Eigen::Quaterniond& q) {
    Eigen::AngleAxisd aa(q);
    double theta = aa.angle();
    if (theta > M_PI) theta -= 2.0 * M_PI;
    return aa.axis() * theta;
}

template <int Rows, int Cols>
void liftedIdentity(double* jacobian) {
    Eigen::Map<Eigen::Matrix<double, Rows, Cols, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    constexpr int n = Rows < Cols ? Rows : Cols;
    J.template topLeftCorner<n, n>().setIdentity();
}

}  // namespace

bool SE3Manifold::Plus(const double* x, const double* delta, double* xPlusDelta) const {
    const Eigen::Matrix<double, 6, 1> d = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(delta);
    toParams(SE3::exp(d) * se3FromParams(x), xPlusDelta);
    return true;
}

bool SE3Manifold::PlusJacobian(const double*, double* jacobian) const {
    liftedIdentity<kSE3Ambient, 6>(jacobian);
    return true;
}

bool SE3Manifold::Minus(const double* y, const double* x, double* yMinusX) const {
    Eigen::Map<Eigen::Matrix<double, 6, 1>> out(yMinusX);
    out = (se3FromParams(y) * se3FromParams(x).inverse()).log();
    return true;
}

bool SE3Manifold::MinusJacobian(const double*, double* jacobian) const {
    liftedIdentity<6, kSE3Ambient>(jacobian);
    return true;
}

bool Sim3Manifold::Plus(const double* x, const double* delta, double* xPlusDelta) const {
    const Eigen::Vector3d w(delta[0], delta[1], delta[2]);
    const Eigen::Vector3d v(delta[3], delta[4], delta[5]);
    const double s = fixScale_ ? 1.0 : std::exp(delta[6]);
    toParams(Sim3(expRotation(w), v, s) * sim3FromParams(x), xPlusDelta);
    return true;
}

bool Sim3Manifold::PlusJacobian(const double*, double* jacobian) const {
    if (fixScale_) {
        liftedIdentity<kSim3Ambient, 6>(jacobian);
    } else {
        liftedIdentity<kSim3Ambient, 7>(jacobian);
    }
    return true;
}

bool Sim3Manifold::Minus(const double* y, const double* x, double* yMinusX) const {
    const Sim3 E = sim3FromParams(y) * sim3FromParams(x).inverse();
    Eigen::Map<Eigen::Vector3d> w(yMinusX), v(yMinusX + 3);
    w = logRotation(E.rotation());
    v = E.translation();
    if (!fixScale_) yMinusX[6] = std::log(E.scale());
    return true;
}

bool Sim3Manifold::MinusJacobian(const double*, double* jacobian) const {
    if (fixScale_) {
        liftedIdentity<6, kSim3Ambient>(jacobian);
    } else {
        liftedIdentity<7, kSim3Ambient>(jacobian);
    }
    return true;
}

}  // namespace slam::detail
