#pragma once
// Private to slam/optimize: camera poses of a bundle adjustment as plain
// Euclidean 6-vectors d = [omega; tau], a chart about the pose T0 each had
// when the problem was built:
//
//   T(d) = (Exp(omega), tau) * T0,  so  Pc = Exp(omega) (R0 X + t0) + tau.
//
// It is the perturbation of SE3Manifold (T <- exp(delta) * T, a rotation
// about the camera centre and a shift in the camera frame) to first order,
// and gives the same adjustments (KITTI-200 and the MH05 segment, RANSAC
// seeds 0-3: every ATE within 0.007 m / 0.0001 m of the manifold's). But a
// block without a manifold costs Ceres less: with one it multiplies every
// residual's ambient Jacobian by the manifold's PlusJacobian (a
// dynamic-size 2x7 by 7x6 product) and updates through a virtual Plus;
// without, a local adjustment takes 7.7 % fewer instructions
// (bench_bundle_adjust, 40 poses, callgrind: 1.774G -> 1.638G).
//
// Rotations and the left Jacobian of SO(3) are computed once per pose and
// evaluation point, by the Ceres evaluation callback, which sees the point
// in the parameter blocks (Ceres copies it there first); the costs read
// them from the pose's ChartedPose.

#include <array>
#include <vector>

#include <ceres/evaluation_callback.h>

#include "slam/geometry/se3.h"

namespace slam::detail {

struct ChartedPose {
    Eigen::Quaterniond q0;
    Eigen::Vector3d t0;
    // At the current evaluation point:
    Eigen::Matrix3d R;    // Exp(omega) R0
    Eigen::Vector3d Rt0;  // Exp(omega) t0
    Eigen::Matrix3d Jl;   // left Jacobian of SO(3) at omega
};

// Left Jacobian of SO(3): Exp(w + dw) = Exp(Jl(w) dw) Exp(w) to first order.
Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& w);

class PoseCharts final : public ceres::EvaluationCallback {
public:
    explicit PoseCharts(const std::vector<SE3>& T0);

    // The parameter block of pose i (6 doubles, 0 at T0).
    double* params(size_t i) { return params_[i].data(); }
    const ChartedPose& charted(size_t i) const { return poses_[i]; }
    // T(d) of pose i at its block's current value.
    SE3 pose(size_t i) const;

    void PrepareForEvaluation(bool evaluateJacobians, bool newEvaluationPoint) override;

private:
    void update(size_t i);

    std::vector<ChartedPose> poses_;
    std::vector<std::array<double, 6>> params_;
};

}  // namespace slam::detail
