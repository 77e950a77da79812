#include "reprojection_costs.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace slam::detail {

namespace {

using RowJ2x7 = Eigen::Matrix<double, 2, kSE3Ambient, Eigen::RowMajor>;
using RowJ2x8 = Eigen::Matrix<double, 2, kSim3Ambient, Eigen::RowMajor>;
using RowJ2x3 = Eigen::Matrix<double, 2, 3, Eigen::RowMajor>;

// Inactive or degenerate: no residual, no gradient.
void zeroOut(double* residuals, double** jacobians, std::initializer_list<int> sizes) {
    residuals[0] = residuals[1] = 0.0;
    if (!jacobians) return;
    int b = 0;
    for (int n : sizes) {
        if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + 2 * n, 0.0);
        ++b;
    }
}

// d(exp(delta) * P)/d(delta) at 0 for delta = [omega; v]: [-[P]x, I].
void poseTangentJacobian(const Eigen::Matrix<double, 2, 3>& dPc, const Eigen::Vector3d& Pc,
                         double* out) {
    Eigen::Map<RowJ2x7> J(out);
    J.leftCols<3>() = -dPc * skew(Pc);
    J.middleCols<3>(3) = dPc;
    J.col(6).setZero();
}

}  // namespace

bool projectWhitened(const PinholeK& k, const Eigen::Vector3d& Pc, const Eigen::Vector2d& uv,
                     double sqrtInfo, double* residual, Eigen::Matrix<double, 2, 3>* dPc) {
    // Points behind the camera are projected like g2o does (and then
    // classified as outliers by depth); only the camera plane is singular.
    if (std::abs(Pc.z()) < 1e-12) return false;
    const double invz = 1.0 / Pc.z();
    const double x = Pc.x() * invz, y = Pc.y() * invz;
    residual[0] = sqrtInfo * (k.fx * x + k.cx - uv.x());
    residual[1] = sqrtInfo * (k.fy * y + k.cy - uv.y());
    if (dPc) {
        *dPc << k.fx * invz, 0, -k.fx * x * invz, 0, k.fy * invz, -k.fy * y * invz;
        *dPc *= sqrtInfo;
    }
    return true;
}

PoseReprojectionCost::PoseReprojectionCost(const Eigen::Vector3d& Xw, const Eigen::Vector2d& uv,
                                           double invSigma2, const PinholeK& k, const char* active)
    : Xw_(Xw), uv_(uv), sqrtInfo_(std::sqrt(invSigma2)), k_(k), active_(active) {}

bool PoseReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
    const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
    const Eigen::Map<const Eigen::Vector3d> t(parameters[0] + 4);
    const Eigen::Vector3d Pc = q * Xw_ + t;
    Eigen::Matrix<double, 2, 3> dPc;
    if (!*active_ || !projectWhitened(k_, Pc, uv_, sqrtInfo_, residuals, jacobians ? &dPc : nullptr)) {
        zeroOut(residuals, jacobians, {kSE3Ambient});
        return true;
    }
    if (jacobians && jacobians[0]) poseTangentJacobian(dPc, Pc, jacobians[0]);
    return true;
}

ChartedPosePointCost::ChartedPosePointCost(const Eigen::Vector2d& uv, double invSigma2, const PinholeK& k,
                                           const char* active, const ChartedPose* pose)
    : uv_(uv), sqrtInfo_(std::sqrt(invSigma2)), k_(k), active_(active), pose_(pose) {}

bool ChartedPosePointCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
    const Eigen::Map<const Eigen::Vector3d> tau(parameters[0] + 3);
    const Eigen::Map<const Eigen::Vector3d> Xw(parameters[1]);
    const Eigen::Vector3d rotated = pose_->R * Xw + pose_->Rt0;  // Exp(omega) (R0 X + t0)
    const Eigen::Vector3d Pc = rotated + tau;
    Eigen::Matrix<double, 2, 3> dPc;
    if (!*active_ || !projectWhitened(k_, Pc, uv_, sqrtInfo_, residuals, jacobians ? &dPc : nullptr)) {
        zeroOut(residuals, jacobians, {6, 3});
        return true;
    }
    if (!jacobians) return true;
    if (jacobians[0]) {
        // d(Exp(omega) y)/d(omega) = -[Exp(omega) y]x Jl(omega).
        Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(jacobians[0]);
        J.leftCols<3>() = -dPc * skew(rotated) * pose_->Jl;
        J.rightCols<3>() = dPc;
    }
    if (jacobians[1]) {
        Eigen::Map<RowJ2x3> Jx(jacobians[1]);
        Jx = dPc * pose_->R;
    }
    return true;
}

Sim3ForwardCost::Sim3ForwardCost(const Eigen::Vector3d& X2, const Eigen::Vector2d& uv1,
                                 double invSigma2, const PinholeK& k1, const char* active)
    : X2_(X2), uv_(uv1), sqrtInfo_(std::sqrt(invSigma2)), k_(k1), active_(active) {}

bool Sim3ForwardCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
    const Sim3 S12 = sim3FromParams(parameters[0]);
    const Eigen::Vector3d y = S12 * X2_;
    Eigen::Matrix<double, 2, 3> dPc;
    if (!*active_ || !projectWhitened(k_, y, uv_, sqrtInfo_, residuals, jacobians ? &dPc : nullptr)) {
        zeroOut(residuals, jacobians, {kSim3Ambient});
        return true;
    }
    if (jacobians && jacobians[0]) {
        // y' = e^sigma exp(omega) y + v: dy = [-[y]x, I, y].
        Eigen::Map<RowJ2x8> J(jacobians[0]);
        J.leftCols<3>() = -dPc * skew(y);
        J.middleCols<3>(3) = dPc;
        J.col(6) = dPc * y;
        J.col(7).setZero();
    }
    return true;
}

Sim3InverseCost::Sim3InverseCost(const Eigen::Vector3d& X1, const Eigen::Vector2d& uv2,
                                 double invSigma2, const PinholeK& k2, const char* active)
    : X1_(X1), uv_(uv2), sqrtInfo_(std::sqrt(invSigma2)), k_(k2), active_(active) {}

bool Sim3InverseCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
    const Sim3 S12 = sim3FromParams(parameters[0]);
    const Sim3 S21 = S12.inverse();
    const Eigen::Vector3d y = S21 * X1_;
    Eigen::Matrix<double, 2, 3> dPc;
    if (!*active_ || !projectWhitened(k_, y, uv_, sqrtInfo_, residuals, jacobians ? &dPc : nullptr)) {
        zeroOut(residuals, jacobians, {kSim3Ambient});
        return true;
    }
    if (jacobians && jacobians[0]) {
        // y' = S21 * D^-1 X1 and D^-1 X1 = e^-sigma exp(-omega) (X1 - v):
        // dz = [[X1]x, -I, -X1], then dy/dz = R21 / s12 = S21's linear part.
        const Eigen::Matrix<double, 2, 3> A =
            dPc * (S21.scale() * S21.rotation().toRotationMatrix());
        Eigen::Map<RowJ2x8> J(jacobians[0]);
        J.leftCols<3>() = A * skew(X1_);
        J.middleCols<3>(3) = -A;
        J.col(6) = -A * X1_;
        J.col(7).setZero();
    }
    return true;
}

}  // namespace slam::detail
