#pragma once
// Private to slam/optimize: whitened reprojection residuals
// r = sqrt(invSigma2) * (project(X) - uv) with analytic Jacobians in the
// lifted form lie_manifolds.h expects. Each cost reads an `active` flag
// owned by the caller: an observation classified as outlier contributes a
// zero residual, so one ceres::Problem can be re-solved with a changing
// inlier set instead of being rebuilt. K is assumed skew-free.

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "lie_manifolds.h"
#include "pose_chart.h"

namespace slam::detail {

struct PinholeK {
    double fx, fy, cx, cy;
    explicit PinholeK(const Eigen::Matrix3d& K)
        : fx(K(0, 0)), fy(K(1, 1)), cx(K(0, 2)), cy(K(1, 2)) {}
};

// Residual and the 2x3 Jacobian with respect to the camera-frame point.
// Returns false (residual left unset) for a point in the camera plane.
bool projectWhitened(const PinholeK& k, const Eigen::Vector3d& Pc, const Eigen::Vector2d& uv,
                     double sqrtInfo, double* residual, Eigen::Matrix<double, 2, 3>* dPc);

// Camera pose [7] observing a fixed world point.
class PoseReprojectionCost final : public ceres::SizedCostFunction<2, kSE3Ambient> {
public:
    PoseReprojectionCost(const Eigen::Vector3d& Xw, const Eigen::Vector2d& uv, double invSigma2,
                         const PinholeK& k, const char* active);
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    Eigen::Vector3d Xw_;
    Eigen::Vector2d uv_;
    double sqrtInfo_;
    PinholeK k_;
    const char* active_;
};

// Camera pose [6] in the chart of pose_chart.h and world point [3], for
// bundle adjustment; the pose's rotation is read from its ChartedPose, which
// the PoseCharts callback keeps at the evaluation point.
class ChartedPosePointCost final : public ceres::SizedCostFunction<2, 6, 3> {
public:
    ChartedPosePointCost(const Eigen::Vector2d& uv, double invSigma2, const PinholeK& k, const char* active,
                         const ChartedPose* pose);
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    Eigen::Vector2d uv_;
    double sqrtInfo_;
    PinholeK k_;
    const char* active_;
    const ChartedPose* pose_;
};

// S12 [8] applied to a camera-2 point, observed in image 1.
class Sim3ForwardCost final : public ceres::SizedCostFunction<2, kSim3Ambient> {
public:
    Sim3ForwardCost(const Eigen::Vector3d& X2, const Eigen::Vector2d& uv1, double invSigma2,
                    const PinholeK& k1, const char* active);
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    Eigen::Vector3d X2_;
    Eigen::Vector2d uv_;
    double sqrtInfo_;
    PinholeK k_;
    const char* active_;
};

// S12^-1 [8] applied to a camera-1 point, observed in image 2.
class Sim3InverseCost final : public ceres::SizedCostFunction<2, kSim3Ambient> {
public:
    Sim3InverseCost(const Eigen::Vector3d& X1, const Eigen::Vector2d& uv2, double invSigma2,
                    const PinholeK& k2, const char* active);
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    Eigen::Vector3d X1_;
    Eigen::Vector2d uv_;
    double sqrtInfo_;
    PinholeK k_;
    const char* active_;
};

}  // namespace slam::detail
