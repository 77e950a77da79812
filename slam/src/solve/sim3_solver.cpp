#include "slam/solve/sim3_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "slam/solve/triangulation.h"

namespace slam {

namespace {

constexpr int kMinimalSet = 3;
// Centred point clouds whose second principal extent is below this fraction
// of the first are treated as collinear.
constexpr double kCollinearRatio = 1e-6;

Eigen::Matrix3Xd toMatrix(const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Matrix3Xd M(3, static_cast<Eigen::Index>(pts.size()));
    for (size_t i = 0; i < pts.size(); ++i) M.col(static_cast<Eigen::Index>(i)) = pts[i];
    return M;
}

}  // namespace

std::optional<Sim3> alignSim3(const std::vector<Eigen::Vector3d>& P1,
                              const std::vector<Eigen::Vector3d>& P2, bool fixScale) {
    if (P1.size() < static_cast<size_t>(kMinimalSet) || P1.size() != P2.size()) return std::nullopt;
    const Eigen::Matrix3Xd src = toMatrix(P2);
    const Eigen::Matrix3Xd dst = toMatrix(P1);
    for (const Eigen::Matrix3Xd* M : {&src, &dst}) {
        const Eigen::Matrix3Xd centred = M->colwise() - M->rowwise().mean();
        const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
        if (!(sv(0) > 0) || sv(1) < kCollinearRatio * sv(0)) return std::nullopt;
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, !fixScale);
    if (!T.allFinite()) return std::nullopt;
    const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
    // Fixed scale is exactly 1 (not the cube root of a rounded determinant).
    const double s = fixScale ? 1.0 : std::cbrt(sR.determinant());
    if (!(s > 0)) return std::nullopt;
    return Sim3(Eigen::Quaterniond(Eigen::Matrix3d(sR / s)), T.topRightCorner<3, 1>(), s);
}

Sim3Solver::Sim3Solver(std::vector<Sim3Correspondence> matches, const Eigen::Matrix3d& K1,
                       const Eigen::Matrix3d& K2, const Sim3SolverParams& params)
    : matches_(std::move(matches)), K1_(K1), K2_(K2), params_(params), rng_(params.seed) {
    const bool feasible =
        matches_.size() >= static_cast<size_t>(std::max(kMinimalSet, params_.minInliers));
    bound_ = feasible ? std::max(params_.maxIterations, 1) : 0;
}

bool Sim3Solver::isInlier(const Sim3& S12, const Sim3Correspondence& m) const {
    const double e1 = reprojectionError2(S12 * m.X2, m.uv1, K1_);
    const double e2 = reprojectionError2(S12.inverse() * m.X1, m.uv2, K2_);
    return e1 < params_.chi2 * m.sigma2_1 && e2 < params_.chi2 * m.sigma2_2;
}

Sim3Estimate Sim3Solver::score(const Sim3& S12) const {
    Sim3Estimate est{S12, std::vector<char>(matches_.size(), 0), 0};
    for (size_t i = 0; i < matches_.size(); ++i) {
        if (!isInlier(S12, matches_[i])) continue;
        est.inliers[i] = 1;
        ++est.nInliers;
    }
    return est;
}

std::optional<Sim3Estimate> Sim3Solver::iterate(int n) {
    const size_t N = matches_.size();
    std::vector<int> pool(N);
    std::vector<Eigen::Vector3d> P1(kMinimalSet), P2(kMinimalSet);
    for (int k = 0; k < n && iterations_ < bound_; ++k, ++iterations_) {
        for (size_t i = 0; i < N; ++i) pool[i] = static_cast<int>(i);
        size_t available = N;
        for (int s = 0; s < kMinimalSet; ++s) {
            const auto r = static_cast<size_t>(rng_() % available);
            const auto& m = matches_[static_cast<size_t>(pool[r])];
            P1[static_cast<size_t>(s)] = m.X1;
            P2[static_cast<size_t>(s)] = m.X2;
            pool[r] = pool[--available];
        }
        const std::optional<Sim3> S12 = alignSim3(P1, P2, params_.fixScale);
        if (!S12) continue;
        Sim3Estimate est = score(*S12);
        if (best_ && est.nInliers <= best_->nInliers) continue;
        // The minimal set fixes the model from three points only; a refit on
        // all its inliers is kept when it explains at least as many matches.
        if (est.nInliers > kMinimalSet) {
            std::vector<Eigen::Vector3d> in1, in2;
            for (size_t i = 0; i < N; ++i) {
                if (!est.inliers[i]) continue;
                in1.push_back(matches_[i].X1);
                in2.push_back(matches_[i].X2);
            }
            if (const std::optional<Sim3> refit = alignSim3(in1, in2, params_.fixScale)) {
                Sim3Estimate refined = score(*refit);
                if (refined.nInliers >= est.nInliers) est = std::move(refined);
            }
        }
        best_ = std::move(est);
        // Adaptive bound: draws needed for `probability` of one all-inlier set.
        const double w = static_cast<double>(best_->nInliers) / static_cast<double>(N);
        const double denom = std::log(1.0 - w * w * w);
        if (denom < 0) {
            const double need = std::ceil(std::log(1.0 - params_.probability) / denom);
            if (need < static_cast<double>(bound_))
                bound_ = std::max(iterations_ + 1, static_cast<int>(need));
        }
    }
    if (best_ && best_->nInliers >= params_.minInliers) return best_;
    return std::nullopt;
}

std::optional<Sim3Estimate> solveSim3Ransac(const std::vector<Sim3Correspondence>& matches,
                                            const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                            const Sim3SolverParams& params) {
    Sim3Solver solver(matches, K1, K2, params);
    return solver.iterate(std::max(params.maxIterations, 1));
}

}  // namespace slam
