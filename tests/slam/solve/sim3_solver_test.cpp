#include "slam/solve/sim3_solver.h"

#include <cstring>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

const Sim3 kS12(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, -1).normalized())),
                Eigen::Vector3d(0.3, -0.2, 0.5), 1.8);

double sim3Error(const Sim3& a, const Sim3& b) {
    return test::rotationErrorDeg(a.rotation().toRotationMatrix(),
                                  b.rotation().toRotationMatrix()) +
           (a.translation() - b.translation()).norm() + std::abs(std::log(a.scale() / b.scale()));
}

TEST(Sim3ClosedForm, RecoversScaleRotationTranslation) {
    std::mt19937_64 rng(40);
    std::vector<Eigen::Vector3d> P1, P2;
    for (const auto& X2 : test::pointsInView(rng, 20, 2, 6)) {
        P2.push_back(X2);
        P1.push_back(kS12 * X2);
    }
    const auto S = alignSim3(P1, P2, false);
    ASSERT_TRUE(S);
    EXPECT_NEAR(S->scale(), 1.8, 1e-10);
    EXPECT_LT(test::rotationErrorDeg(S->rotation().toRotationMatrix(),
                                     kS12.rotation().toRotationMatrix()),
              1e-8);
    EXPECT_LT((S->translation() - kS12.translation()).norm(), 1e-10);

    // Three points are enough.
    const auto S3 = alignSim3({P1[0], P1[1], P1[2]}, {P2[0], P2[1], P2[2]}, false);
    ASSERT_TRUE(S3);
    EXPECT_LT(sim3Error(*S3, kS12), 1e-8);
}

TEST(Sim3ClosedForm, FixedScaleKeepsUnitScale) {
    std::mt19937_64 rng(41);
    const Sim3 rigid(kS12.rotation(), kS12.translation(), 1.0);
    std::vector<Eigen::Vector3d> P1, P2;
    for (const auto& X2 : test::pointsInView(rng, 20, 2, 6)) {
        P2.push_back(X2);
        P1.push_back(rigid * X2);
    }
    const auto S = alignSim3(P1, P2, true);
    ASSERT_TRUE(S);
    EXPECT_EQ(S->scale(), 1.0);
    EXPECT_LT(sim3Error(*S, rigid), 1e-8);
    // With a true scale of 1.8 the fixed-scale fit stays at 1.
    for (auto& p : P1) p = kS12 * rigid.inverse() * p;
    EXPECT_EQ(alignSim3(P1, P2, true)->scale(), 1.0);
}

TEST(Sim3ClosedForm, RejectsCollinearAndTooFew) {
    std::vector<Eigen::Vector3d> line{{0, 0, 1}, {0, 0, 2}, {0, 0, 3}, {0, 0, 4}};
    EXPECT_FALSE(alignSim3(line, line, false));
    EXPECT_FALSE(alignSim3({{0, 0, 1}, {1, 0, 1}}, {{0, 0, 1}, {1, 0, 1}}, false));
    EXPECT_FALSE(alignSim3({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {{0, 0, 1}, {1, 0, 1}}, false));
}

std::vector<Sim3Correspondence> makeMatches(uint64_t seed, int n, double outlierRatio,
                                            std::vector<char>& outlier) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 0.7);
    std::uniform_real_distribution<double> unit(0, 1);
    const Eigen::Matrix3d K = test::intrinsics();
    std::vector<Sim3Correspondence> m;
    for (const auto& X2 : test::pointsInView(rng, n, 3, 8)) {
        const Eigen::Vector3d X1 = kS12 * X2;
        if (X1.z() <= 0) continue;
        Sim3Correspondence c;
        c.X1 = X1;
        c.X2 = X2;
        c.uv1 = test::project(K, X1) + Eigen::Vector2d(noise(rng), noise(rng));
        c.uv2 = test::project(K, X2) + Eigen::Vector2d(noise(rng), noise(rng));
        // Each keyframe's own map point estimate carries some noise too.
        c.X1 += Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 0.002 * X1.z();
        c.X2 += Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 0.002 * X2.z();
        const bool out = unit(rng) < outlierRatio;
        if (out) c.X1 = kS12 * test::pointsInView(rng, 1, 3, 8)[0];  // wrong map point
        c.sigma2_1 = c.sigma2_2 = 1.0;
        outlier.push_back(out ? 1 : 0);
        m.push_back(c);
    }
    return m;
}

TEST(Sim3Ransac, FindsSimilarityAmongOutliers) {
    std::vector<char> outlier;
    const auto m = makeMatches(42, 150, 0.4, outlier);
    Sim3SolverParams p;
    p.seed = 3;
    const auto r = solveSim3Ransac(m, test::intrinsics(), test::intrinsics(), p);
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->S12.scale(), 1.8, 0.02);
    EXPECT_LT(test::rotationErrorDeg(r->S12.rotation().toRotationMatrix(),
                                     kS12.rotation().toRotationMatrix()),
              0.5);
    int trueIn = 0, falseIn = 0;
    for (size_t i = 0; i < m.size(); ++i)
        if (r->inliers[i]) (outlier[i] ? falseIn : trueIn)++;
    const auto nIn = std::count(outlier.begin(), outlier.end(), 0);
    EXPECT_GE(trueIn, 0.9 * static_cast<double>(nIn));
    EXPECT_LE(falseIn, 2);
    EXPECT_EQ(r->nInliers, trueIn + falseIn);
}

TEST(Sim3Ransac, IncrementalIterationAndDeterminism) {
    std::vector<char> outlier;
    const auto m = makeMatches(43, 120, 0.5, outlier);
    Sim3SolverParams p;
    p.seed = 9;
    Sim3Solver a(m, test::intrinsics(), test::intrinsics(), p);
    std::optional<Sim3Estimate> ra;
    while (!a.exhausted()) {
        if (auto e = a.iterate(5)) ra = e;
    }
    const auto rb = solveSim3Ransac(m, test::intrinsics(), test::intrinsics(), p);
    ASSERT_TRUE(ra && rb);
    EXPECT_EQ(
        std::memcmp(ra->S12.translation().data(), rb->S12.translation().data(), 3 * sizeof(double)),
        0);
    EXPECT_EQ(ra->S12.scale(), rb->S12.scale());
    EXPECT_EQ(ra->inliers, rb->inliers);
}

TEST(Sim3Ransac, TooFewMatchesIsExhaustedAtOnce) {
    std::vector<char> outlier;
    const auto m = makeMatches(44, 10, 0.0, outlier);
    Sim3Solver s(m, test::intrinsics(), test::intrinsics(), Sim3SolverParams{});
    EXPECT_TRUE(s.exhausted());
    EXPECT_FALSE(s.iterate(10));
}

}  // namespace
}  // namespace slam
