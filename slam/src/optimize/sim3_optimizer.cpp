#include "slam/optimize/sim3_optimizer.h"

#include <array>
#include <cmath>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "lie_manifolds.h"
#include "reprojection_costs.h"
#include "slam/solve/triangulation.h"

namespace slam {

int optimizeSim3(Sim3& S12, const std::vector<Sim3Correspondence>& matches,
                 const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2, std::vector<char>& outlier,
                 const Sim3OptimizeOptions& options) {
    outlier.assign(matches.size(), 0);
    if (matches.empty()) return 0;

    std::array<double, detail::kSim3Ambient> params{};
    detail::toParams(S12, params.data());
    std::vector<char> active(matches.size(), 1);

    detail::Sim3Manifold manifold(options.fixScale);
    ceres::HuberLoss loss(std::sqrt(options.chi2));
    ceres::Problem::Options problemOptions;
    problemOptions.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problemOptions);
    const detail::PinholeK k1(K1), k2(K2);
    for (size_t i = 0; i < matches.size(); ++i) {
        const Sim3Correspondence& m = matches[i];
        problem.AddResidualBlock(
            new detail::Sim3ForwardCost(m.X2, m.uv1, 1.0 / m.sigma2_1, k1, &active[i]), &loss,
            params.data());
        problem.AddResidualBlock(
            new detail::Sim3InverseCost(m.X1, m.uv2, 1.0 / m.sigma2_2, k2, &active[i]), &loss,
            params.data());
    }
    problem.SetManifold(params.data(), &manifold);

    ceres::Solver::Options solverOptions;
    solverOptions.linear_solver_type = ceres::DENSE_QR;
    solverOptions.num_threads = 1;
    solverOptions.logging_type = ceres::SILENT;
    solverOptions.minimizer_progress_to_stdout = false;

    auto consistent = [&](const Sim3& S, const Sim3Correspondence& m) {
        return reprojectionError2(S * m.X2, m.uv1, K1) / m.sigma2_1 <= options.chi2 &&
               reprojectionError2(S.inverse() * m.X1, m.uv2, K2) / m.sigma2_2 <= options.chi2;
    };
    auto removeOutliers = [&] {
        const Sim3 S = detail::sim3FromParams(params.data());
        int nBad = 0;
        for (size_t i = 0; i < matches.size(); ++i) {
            if (!active[i] || consistent(S, matches[i])) continue;
            active[i] = 0;
            outlier[i] = 1;
            ++nBad;
        }
        return nBad;
    };

    ceres::Solver::Summary summary;
    solverOptions.max_num_iterations = options.iterations;
    ceres::Solve(solverOptions, &problem, &summary);
    const int nBad = removeOutliers();
    if (static_cast<int>(matches.size()) - nBad < options.minInliers) {
        outlier.assign(matches.size(), 0);
        return 0;
    }
    solverOptions.max_num_iterations = nBad > 0 ? options.refineIterations : options.iterations;
    ceres::Solve(solverOptions, &problem, &summary);
    const int nBadAfter = removeOutliers();

    S12 = detail::sim3FromParams(params.data());
    return static_cast<int>(matches.size()) - nBad - nBadAfter;
}

}  // namespace slam
