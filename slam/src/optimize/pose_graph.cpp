#include "slam/optimize/pose_graph.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <ceres/solver.h>

namespace slam {

namespace {

// Node layout: [qx qy qz qw tx ty tz log(s)]; the log keeps s positive.
constexpr int kNodeSize = 8;

struct Sim3EdgeResidual {
    Sim3EdgeResidual(const Sim3& Sji, double weight)
        : qji(Sji.rotation()),
          tji(Sji.translation()),
          logsji(std::log(Sji.scale())),
          sqrtWeight(std::sqrt(weight)) {}

    template <typename T>
    bool operator()(const T* ni, const T* nj, T* r) const {
        using std::exp;
        using Quat = Eigen::Quaternion<T>;
        using Vec3 = Eigen::Matrix<T, 3, 1>;
        const Eigen::Map<const Quat> qi(ni), qj(nj);
        const Eigen::Map<const Vec3> ti(ni + 4), tj(nj + 4);
        const T& lsi = ni[7];
        const T& lsj = nj[7];
        // Sjw^-1 = (qj^-1, -qj^-1 tj / sj, 1 / sj).
        const Quat qjInv = qj.conjugate();
        const Vec3 tjInv = -(qjInv * tj) * exp(-lsj);
        // A = Siw * Sjw^-1.
        const Quat qA = qi * qjInv;
        const Vec3 tA = exp(lsi) * (qi * tjInv) + ti;
        // E = Sji * A.
        const Quat qm = qji.template cast<T>();
        Quat qE = qm * qA;
        const Vec3 tE = T(std::exp(logsji)) * (qm * tA) + tji.template cast<T>();
        const T lsE = T(logsji) + lsi - lsj;
        // q and -q are the same rotation: measure the short way round.
        if (qE.w() < T(0)) qE.coeffs() = -qE.coeffs();
        const T w(sqrtWeight);
        r[0] = w * T(2) * qE.x();
        r[1] = w * T(2) * qE.y();
        r[2] = w * T(2) * qE.z();
        r[3] = w * tE.x();
        r[4] = w * tE.y();
        r[5] = w * tE.z();
        r[6] = w * lsE;
        return true;
    }

    Eigen::Quaterniond qji;
    Eigen::Vector3d tji;
    double logsji;
    double sqrtWeight;
};

void validate(const std::vector<PoseGraphNode>& nodes, const std::vector<PoseGraphEdge>& edges) {
    for (size_t k = 0; k < edges.size(); ++k) {
        const PoseGraphEdge& e = edges[k];
        const bool inRange = e.i >= 0 && e.j >= 0 && static_cast<size_t>(e.i) < nodes.size() &&
                             static_cast<size_t>(e.j) < nodes.size();
        if (!inRange || e.i == e.j || !(e.weight > 0) || !(e.Sji.scale() > 0)) {
            throw std::invalid_argument(
                "optimizePoseGraph: edge " + std::to_string(k) + " (" + std::to_string(e.i) +
                " -> " + std::to_string(e.j) + ", weight " + std::to_string(e.weight) +
                ") is invalid for " + std::to_string(nodes.size()) + " nodes");
        }
    }
}

}  // namespace

void optimizePoseGraph(std::vector<PoseGraphNode>& nodes, const std::vector<PoseGraphEdge>& edges,
                       int iterations) {
    validate(nodes, edges);
    if (edges.empty() || iterations <= 0) return;

    std::vector<std::array<double, kNodeSize>> params(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
        const Sim3& S = nodes[i].Scw;
        Eigen::Map<Eigen::Vector4d>(params[i].data()) = S.rotation().coeffs();
        Eigen::Map<Eigen::Vector3d>(params[i].data() + 4) = S.translation();
        params[i][7] = std::log(S.scale());
    }

    using NodeManifold =
        ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<4>>;
    NodeManifold manifold{ceres::EigenQuaternionManifold{}, ceres::EuclideanManifold<4>{}};
    ceres::Problem::Options problemOptions;
    problemOptions.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problemOptions);
    std::vector<char> used(nodes.size(), 0);
    for (const PoseGraphEdge& e : edges) {
        auto* cost = new ceres::AutoDiffCostFunction<Sim3EdgeResidual, 7, kNodeSize, kNodeSize>(
            new Sim3EdgeResidual(e.Sji, e.weight));
        problem.AddResidualBlock(cost, nullptr, params[static_cast<size_t>(e.i)].data(),
                                 params[static_cast<size_t>(e.j)].data());
        used[static_cast<size_t>(e.i)] = used[static_cast<size_t>(e.j)] = 1;
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
        if (!used[i]) continue;
        problem.SetManifold(params[i].data(), &manifold);
        if (nodes[i].fixed) problem.SetParameterBlockConstant(params[i].data());
    }

    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    options.max_num_iterations = iterations;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);

    for (size_t i = 0; i < nodes.size(); ++i) {
        if (!used[i] || nodes[i].fixed) continue;
        const double* p = params[i].data();
        nodes[i].Scw = Sim3(Eigen::Quaterniond(p[3], p[0], p[1], p[2]),
                            Eigen::Vector3d(p[4], p[5], p[6]), std::exp(p[7]));
    }
}

}  // namespace slam
