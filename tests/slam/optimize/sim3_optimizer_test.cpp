#include "slam/optimize/sim3_optimizer.h"

#include <cstring>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

const Sim3 kS12(Eigen::Quaterniond(Eigen::AngleAxisd(0.3,
                                                     Eigen::Vector3d(0.2, 1, 0.1).normalized())),
                Eigen::Vector3d(0.5, -0.1, 0.3), 1.6);

std::vector<Sim3Correspondence> makeMatches(uint64_t seed, int n, double outlierRatio,
                                            const Sim3& S12, std::vector<char>& outlier) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 1);
    std::uniform_real_distribution<double> unit(0, 1), angle(0, 2 * M_PI);
    const Eigen::Matrix3d K = test::intrinsics();
    std::vector<Sim3Correspondence> m;
    for (const auto& X2 : test::pointsInView(rng, n, 3, 8)) {
        const Eigen::Vector3d X1 = S12 * X2;
        if (X1.z() <= 0 || !test::inImage(test::project(K, X1))) continue;
        Sim3Correspondence c;
        c.X1 = X1;
        c.X2 = X2;
        c.uv1 = test::project(K, X1) + 0.5 * Eigen::Vector2d(noise(rng), noise(rng));
        c.uv2 = test::project(K, X2) + 0.5 * Eigen::Vector2d(noise(rng), noise(rng));
        const bool out = unit(rng) < outlierRatio;
        if (out) {
            const double a = angle(rng);
            c.uv1 += 25 * Eigen::Vector2d(std::cos(a), std::sin(a));
        }
        outlier.push_back(out ? 1 : 0);
        m.push_back(c);
    }
    return m;
}

Sim3 perturbed(const Sim3& S) {
    return Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 0, 1).normalized())) *
                    S.rotation(),
                S.translation() + Eigen::Vector3d(0.05, -0.03, 0.04), S.scale() * 1.05);
}

TEST(Sim3Optimizer, RefinesPerturbedSimilarityAndFlagsOutliers) {
    std::vector<char> injected;
    const auto m = makeMatches(80, 200, 0.2, kS12, injected);
    Sim3 S = perturbed(kS12);
    std::vector<char> outlier;
    const int nIn = optimizeSim3(S, m, test::intrinsics(), test::intrinsics(), outlier);
    EXPECT_NEAR(S.scale(), kS12.scale(), 0.005);
    EXPECT_LT(
        test::rotationErrorDeg(S.rotation().toRotationMatrix(), kS12.rotation().toRotationMatrix()),
        0.05);
    EXPECT_LT((S.translation() - kS12.translation()).norm(), 0.01);
    int caught = 0, falseAlarm = 0, nInjected = 0;
    for (size_t i = 0; i < m.size(); ++i) {
        nInjected += injected[i];
        if (outlier[i]) (injected[i] ? caught : falseAlarm)++;
    }
    EXPECT_EQ(caught, nInjected);
    EXPECT_LE(falseAlarm, 3);  // chi2 10 on 0.5 px noise: almost never
    EXPECT_EQ(nIn, static_cast<int>(m.size()) - caught - falseAlarm);
}

TEST(Sim3Optimizer, FixedScaleKeepsScale) {
    std::vector<char> injected;
    const Sim3 rigid(kS12.rotation(), kS12.translation(), 1.0);
    const auto m = makeMatches(81, 150, 0.1, rigid, injected);
    Sim3 S(perturbed(rigid).rotation(), perturbed(rigid).translation(), 1.0);
    std::vector<char> outlier;
    Sim3OptimizeOptions o;
    o.fixScale = true;
    EXPECT_GE(optimizeSim3(S, m, test::intrinsics(), test::intrinsics(), outlier, o),
              0.85 * static_cast<double>(m.size()));
    EXPECT_EQ(S.scale(), 1.0);
    EXPECT_LT((S.translation() - rigid.translation()).norm(), 0.01);
}

TEST(Sim3Optimizer, GivesUpWithTooFewInliersAndIsDeterministic) {
    std::vector<char> injected;
    // Nearly every match is wrong in image 1: fewer than minInliers survive.
    const auto junk = makeMatches(83, 120, 0.95, kS12, injected);
    const Sim3 start = perturbed(kS12);
    Sim3 S = start;
    std::vector<char> outlier;
    EXPECT_EQ(optimizeSim3(S, junk, test::intrinsics(), test::intrinsics(), outlier), 0);
    EXPECT_EQ(S.translation(), start.translation());

    injected.clear();
    const auto m = makeMatches(82, 120, 0.3, kS12, injected);

    Sim3 a = perturbed(kS12), b = perturbed(kS12);
    std::vector<char> oa, ob;
    optimizeSim3(a, m, test::intrinsics(), test::intrinsics(), oa);
    optimizeSim3(b, m, test::intrinsics(), test::intrinsics(), ob);
    EXPECT_EQ(std::memcmp(a.translation().data(), b.translation().data(), 24), 0);
    EXPECT_EQ(a.scale(), b.scale());
    EXPECT_EQ(oa, ob);
}

}  // namespace
}  // namespace slam
