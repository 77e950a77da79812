#include "pose_chart.h"

#include <cmath>

#include "lie_manifolds.h"

namespace slam::detail {

Eigen::Matrix3d leftJacobianSO3(const Eigen::Vector3d& w) {
    const double th2 = w.squaredNorm();
    const Eigen::Matrix3d W = skew(w);
    if (th2 < 1e-16) return Eigen::Matrix3d::Identity() + 0.5 * W;
    const double th = std::sqrt(th2);
    return Eigen::Matrix3d::Identity() + (1.0 - std::cos(th)) / th2 * W +
           (th - std::sin(th)) / (th2 * th) * W * W;
}

PoseCharts::PoseCharts(const std::vector<SE3>& T0) : poses_(T0.size()), params_(T0.size()) {
    for (size_t i = 0; i < T0.size(); ++i) {
        poses_[i].q0 = T0[i].rotation();
        poses_[i].t0 = T0[i].translation();
        params_[i].fill(0.0);
        update(i);
    }
}

void PoseCharts::update(size_t i) {
    const Eigen::Vector3d w(params_[i][0], params_[i][1], params_[i][2]);
    const Eigen::Matrix3d E = expRotation(w).toRotationMatrix();
    ChartedPose& p = poses_[i];
    p.R = E * p.q0.toRotationMatrix();
    p.Rt0 = E * p.t0;
    p.Jl = leftJacobianSO3(w);
}

SE3 PoseCharts::pose(size_t i) const {
    const auto& d = params_[i];
    const Eigen::Vector3d w(d[0], d[1], d[2]);
    const Eigen::Quaterniond E = expRotation(w);
    const ChartedPose& p = poses_[i];
    return {E * p.q0, E * p.t0 + Eigen::Vector3d(d[3], d[4], d[5])};
}

void PoseCharts::PrepareForEvaluation(bool, bool newEvaluationPoint) {
    if (!newEvaluationPoint) return;
    for (size_t i = 0; i < poses_.size(); ++i) update(i);
}

}  // namespace slam::detail
