// Micro benchmark of bundleAdjust (not a test): the dense against the sparse
// Schur solver on local-BA shaped problems of growing size, to place
// kBADenseSchurMaxPoses. After Google Benchmark's table it prints the
// sparse/dense CPU ratio per size (poses including the 2 fixed), both
// measured in this process:
//   bench_bundle_adjust [--benchmark_filter=/60/] [--benchmark_repetitions=3]
//
// The scene is a corridor: keyframes 1.5 m apart looking sideways at a wall
// of points 6-14 m away, so that each point is seen by about 8 keyframes
// and there are about 64 points per keyframe, 7 observations per point, as
// in the local adjustments of the EuRoC MH05 segment (42 poses, 2657 points,
// 18222 observations).
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_main.h"
#include "slam/optimize/bundle_adjuster.h"
#include "synthetic.h"

namespace {

struct Problem {
    std::vector<slam::BAPose> poses;
    std::vector<slam::BAPoint> points;
    std::vector<slam::BAObservation> obs;
};

Problem corridor(int nPoses) {
    std::mt19937_64 rng(static_cast<uint64_t>(nPoses));
    std::normal_distribution<double> noise(0, 1);
    std::uniform_real_distribution<double> unit(0, 1);
    constexpr double kStep = 1.5;
    const Eigen::Matrix3d K = slam::test::intrinsics();
    std::vector<slam::SE3> truth;
    for (int i = 0; i < nPoses; ++i)
        truth.push_back(slam::test::pose(0, 0, 0, Eigen::Vector3d(kStep * i, 0, 0)).inverse());
    const double span = kStep * (nPoses - 1);
    std::uniform_real_distribution<double> px(-6, span + 6), py(-3.5, 3.5), pz(6, 14);
    Problem p;
    for (int i = 0; i < nPoses; ++i) {
        Eigen::Matrix<double, 6, 1> xi;
        for (int k = 0; k < 6; ++k) xi[k] = noise(rng) * (k < 3 ? 0.01 : 0.05);
        const bool fixed = i < 2;
        p.poses.push_back({fixed ? truth[size_t(i)] : slam::SE3::exp(xi) * truth[size_t(i)], fixed});
    }
    const int nPoints = 64 * nPoses;
    for (int j = 0; j < nPoints; ++j) {
        const Eigen::Vector3d X(px(rng), py(rng), pz(rng));
        bool seen = false;
        for (int i = 0; i < nPoses; ++i) {
            const Eigen::Vector3d Xc = truth[size_t(i)] * X;
            Eigen::Vector2d uv = slam::test::project(K, Xc);
            if (!slam::test::inImage(uv)) continue;
            uv += 0.5 * Eigen::Vector2d(noise(rng), noise(rng));
            if (unit(rng) < 0.02) uv += Eigen::Vector2d(25, -20);  // gross outlier
            p.obs.push_back({i, static_cast<int>(p.points.size()), uv, 4.0});
            seen = true;
        }
        if (seen)
            p.points.push_back({X + 0.1 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng))});
    }
    return p;
}

void BM_BundleAdjust(benchmark::State& state) {
    const Problem scene = corridor(static_cast<int>(state.range(0)));
    slam::BAOptions options;
    options.linearSolver = state.range(1) ? slam::BALinearSolver::SparseSchur
                                          : slam::BALinearSolver::DenseSchur;
    for (auto _ : state) {
        Problem p = scene;
        const slam::BAResult r =
            slam::bundleAdjust(p.poses, p.points, p.obs, slam::test::intrinsics(), options);
        benchmark::DoNotOptimize(r.finalCost);
    }
    state.counters["obs"] = static_cast<double>(scene.obs.size());
    state.counters["points"] = static_cast<double>(scene.points.size());
    state.SetLabel(state.range(1) ? "sparse" : "dense");
}
BENCHMARK(BM_BundleAdjust)
    ->ArgsProduct({{20, 40, 60, 80, 120, 160, 240}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    kpnslam::test::TwoWayRatioReporter reporter("dense ms", "sparse ms");
    return kpnslam::test::runBenchmarks(argc, argv, &reporter);
}
