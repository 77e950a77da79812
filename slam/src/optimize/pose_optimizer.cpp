#include "slam/optimize/pose_optimizer.h"

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "lie_manifolds.h"
#include "reprojection_costs.h"

namespace slam {

namespace {

constexpr double kChi2Mono = 5.991;  // 95 % for 2 dof
constexpr int kRounds = 4;
constexpr int kIterationsPerRound = 10;
// Below this many inliers the pose is not worth refining further.
constexpr int kMinInliersToContinue = 10;

}  // namespace

int optimizePose(SE3& Tcw, const std::vector<PoseObservation>& obs, const Eigen::Matrix3d& K,
                 std::vector<char>& outlier) {
    if (outlier.size() != obs.size()) outlier.assign(obs.size(), 0);
    if (obs.size() < 3) return 0;

    std::array<double, detail::kSE3Ambient> pose{};
    detail::toParams(Tcw, pose.data());
    std::vector<char> active(obs.size());
    for (size_t i = 0; i < obs.size(); ++i) active[i] = outlier[i] ? 0 : 1;

    // Declared before the problem, which borrows them.
    detail::SE3Manifold manifold;
    ceres::LossFunctionWrapper loss(new ceres::HuberLoss(std::sqrt(kChi2Mono)),
                                    ceres::TAKE_OWNERSHIP);
    // The costs in one array, in the order Ceres evaluates them.
    std::vector<std::optional<detail::PoseReprojectionCost>> costs(obs.size());
    ceres::Problem::Options problemOptions;
    problemOptions.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.disable_all_safety_checks = true;  // one block, added here
    ceres::Problem problem(problemOptions);
    const detail::PinholeK k(K);
    for (size_t i = 0; i < obs.size(); ++i) {
        problem.AddResidualBlock(&costs[i].emplace(obs[i].Xw, obs[i].uv, obs[i].invSigma2, k, &active[i]), &loss,
                                 pose.data());
    }
    problem.SetManifold(pose.data(), &manifold);

    ceres::Solver::Options options;
    // A 6x6 normal system: Cholesky is the cheapest exact solver.
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    options.max_num_iterations = kIterationsPerRound;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;

    int nBad = 0;
    for (int round = 0; round < kRounds; ++round) {
        ceres::Solver::Summary summary;
        ceres::Solve(options, &problem, &summary);

        const SE3 T = detail::se3FromParams(pose.data());
        nBad = 0;
        for (size_t i = 0; i < obs.size(); ++i) {
            const Eigen::Vector3d Pc = T * obs[i].Xw;
            bool bad = !(Pc.z() > 0);
            if (!bad) {
                const Eigen::Vector2d uv(K(0, 0) * Pc.x() / Pc.z() + K(0, 2),
                                         K(1, 1) * Pc.y() / Pc.z() + K(1, 2));
                bad = !((uv - obs[i].uv).squaredNorm() * obs[i].invSigma2 <= kChi2Mono);
            }
            outlier[i] = bad ? 1 : 0;
            active[i] = bad ? 0 : 1;
            nBad += bad ? 1 : 0;
        }
        // The last round refines the inliers with a plain quadratic cost.
        if (round == kRounds - 2) loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
        if (static_cast<int>(obs.size()) - nBad < kMinInliersToContinue) break;
    }
    Tcw = detail::se3FromParams(pose.data());
    return static_cast<int>(obs.size()) - nBad;
}

}  // namespace slam
