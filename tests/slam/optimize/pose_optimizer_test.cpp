#include "slam/optimize/pose_optimizer.h"

#include <chrono>
#include <cstring>
#include <iostream>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

struct PoseScene {
    SE3 Tcw;
    std::vector<PoseObservation> obs;
    std::vector<char> injected;
};

PoseScene makeScene(uint64_t seed, int n, double outlierRatio) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 0.5);
    std::uniform_real_distribution<double> unit(0, 1), angle(0, 2 * M_PI);
    PoseScene s;
    s.Tcw = test::pose(0.1, 0.3, -0.05, Eigen::Vector3d(0.4, -0.2, 1.5));
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 Twc = s.Tcw.inverse();
    for (const Eigen::Vector3d& Xc : test::pointsInView(rng, n, 2, 20)) {
        // Pyramid levels 0..3 with scale factor 1.2: sigma2 = 1.44^level.
        const int level = static_cast<int>(unit(rng) * 4);
        const double sigma2 = std::pow(1.44, level);
        Eigen::Vector2d uv =
            test::project(K, Xc) + std::sqrt(sigma2) * Eigen::Vector2d(noise(rng), noise(rng));
        const bool out = unit(rng) < outlierRatio;
        if (out) {
            const double a = angle(rng);
            uv += (15 + 30 * unit(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a));
        }
        s.obs.push_back({Twc * Xc, uv, 1.0 / sigma2});
        s.injected.push_back(out ? 1 : 0);
    }
    return s;
}

SE3 perturb(const SE3& T) {
    Eigen::Matrix<double, 6, 1> xi;
    xi << 0.02, -0.03, 0.015, 0.08, -0.05, 0.1;  // ~2 degrees, ~14 cm
    return SE3::exp(xi) * T;
}

TEST(PoseOptimizer, RecoversPerturbedPoseAndFlagsOutliers) {
    const PoseScene s = makeScene(50, 300, 0.15);
    SE3 T = perturb(s.Tcw);
    std::vector<char> outlier;
    const int nIn = optimizePose(T, s.obs, test::intrinsics(), outlier);
    EXPECT_LT(test::rotationErrorDeg(T.rotationMatrix(), s.Tcw.rotationMatrix()), 0.05);
    EXPECT_LT((T.centre() - s.Tcw.centre()).norm(), 0.01);
    ASSERT_EQ(outlier.size(), s.obs.size());
    int caught = 0, falseAlarm = 0, injected = 0;
    for (size_t i = 0; i < outlier.size(); ++i) {
        injected += s.injected[i];
        if (outlier[i]) (s.injected[i] ? caught : falseAlarm)++;
    }
    EXPECT_EQ(caught, injected);  // all are >= 15 px off
    // chi2 > 5.991 rejects ~5 % of true inliers by construction.
    EXPECT_LT(falseAlarm, 0.1 * (static_cast<double>(s.obs.size()) - injected));
    EXPECT_EQ(nIn, static_cast<int>(s.obs.size()) - caught - falseAlarm);
}

TEST(PoseOptimizer, ReincludesWronglyFlaggedInliers) {
    const PoseScene s = makeScene(51, 200, 0.0);
    SE3 T = perturb(s.Tcw);
    std::vector<char> outlier(s.obs.size(), 1);  // everything claimed outlier except a few
    for (size_t i = 0; i < 40; ++i) outlier[i] = 0;
    const int nIn = optimizePose(T, s.obs, test::intrinsics(), outlier);
    EXPECT_GT(nIn, 180);
    EXPECT_LT(test::rotationErrorDeg(T.rotationMatrix(), s.Tcw.rotationMatrix()), 0.05);
}

TEST(PoseOptimizer, TooFewObservationsLeavePoseUnchanged) {
    const PoseScene s = makeScene(52, 2, 0.0);
    SE3 T = perturb(s.Tcw);
    const SE3 before = T;
    std::vector<char> outlier;
    EXPECT_EQ(optimizePose(T, s.obs, test::intrinsics(), outlier), 0);
    EXPECT_EQ(T.translation(), before.translation());
}

TEST(PoseOptimizer, DeterministicBitForBit) {
    const PoseScene s = makeScene(53, 300, 0.2);
    SE3 a = perturb(s.Tcw), b = perturb(s.Tcw);
    std::vector<char> oa, ob;
    optimizePose(a, s.obs, test::intrinsics(), oa);
    optimizePose(b, s.obs, test::intrinsics(), ob);
    EXPECT_EQ(
        std::memcmp(a.rotation().coeffs().data(), b.rotation().coeffs().data(), 4 * sizeof(double)),
        0);
    EXPECT_EQ(std::memcmp(a.translation().data(), b.translation().data(), 3 * sizeof(double)), 0);
    EXPECT_EQ(oa, ob);
}

TEST(PoseOptimizer, TimingPrintout) {
    const PoseScene s = makeScene(54, 300, 0.1);
    constexpr int kRuns = 50;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = test::threadCpuMs();
    for (int r = 0; r < kRuns; ++r) {
        SE3 T = perturb(s.Tcw);
        std::vector<char> outlier;
        optimizePose(T, s.obs, test::intrinsics(), outlier);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        kRuns;
    const double cpu = (test::threadCpuMs() - c0) / kRuns;
    std::cout << "[timing] optimizePose, 300 observations: " << ms << " ms wall, " << cpu
              << " ms thread CPU per call\n";
    SUCCEED();
}

}  // namespace
}  // namespace slam
