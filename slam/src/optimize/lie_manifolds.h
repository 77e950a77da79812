#pragma once
// Private to slam/optimize: Ceres manifolds for SE(3) and Sim(3) stored as
// plain arrays, with left-multiplicative updates (T <- exp(delta) * T).
//
// The cost functions of this folder compute their Jacobians directly with
// respect to the tangent delta at delta = 0 and write them into the first
// columns of the ambient Jacobian; PlusJacobian is therefore [I; 0], so
// Ceres's product ambient x PlusJacobian yields exactly the tangent
// Jacobian. This avoids differentiating through the quaternion and keeps
// the per-residual work to a handful of multiplications. Only costs written
// this way may be used with these manifolds.
//
// Layouts: SE3 = [qx qy qz qw tx ty tz] (Eigen coefficient order),
//          Sim3 = [qx qy qz qw tx ty tz s].
// Stateless, so one instance may be shared by any number of blocks.

#include <ceres/manifold.h>

#include "slam/geometry/se3.h"

namespace slam::detail {

constexpr int kSE3Ambient = 7;
constexpr int kSim3Ambient = 8;

void toParams(const SE3& T, double* p);
SE3 se3FromParams(const double* p);
void toParams(const Sim3& S, double* p);
Sim3 sim3FromParams(const double* p);

// exp of a rotation vector.
Eigen::Quaterniond expRotation(const Eigen::Vector3d& w);

// Tangent [omega; v] (the order of SE3::exp).
class SE3Manifold final : public ceres::Manifold {
public:
    int AmbientSize() const override { return kSE3Ambient; }
    int TangentSize() const override { return 6; }
    bool Plus(const double* x, const double* delta, double* xPlusDelta) const override;
    bool PlusJacobian(const double* x, double* jacobian) const override;
    bool Minus(const double* y, const double* x, double* yMinusX) const override;
    bool MinusJacobian(const double* x, double* jacobian) const override;
};

// Tangent [omega; v; sigma] with S <- (exp(omega), v, e^sigma) * S; with a
// fixed scale the tangent is [omega; v] and s never changes.
class Sim3Manifold final : public ceres::Manifold {
public:
    explicit Sim3Manifold(bool fixScale) : fixScale_(fixScale) {}
    int AmbientSize() const override { return kSim3Ambient; }
    int TangentSize() const override { return fixScale_ ? 6 : 7; }
    bool Plus(const double* x, const double* delta, double* xPlusDelta) const override;
    bool PlusJacobian(const double* x, double* jacobian) const override;
    bool Minus(const double* y, const double* x, double* yMinusX) const override;
    bool MinusJacobian(const double* x, double* jacobian) const override;

private:
    bool fixScale_;
};

}  // namespace slam::detail
