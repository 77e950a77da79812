#include <gtest/gtest.h>

#include <random>

#include "slam/io/ate.h"

namespace slam {
namespace {

std::vector<Eigen::Vector3d> cloud(size_t n, uint64_t seed) {
    std::mt19937_64 rng(seed);  // fixed by the standard, unlike the distributions
    auto u = [&](double lo, double hi) {
        return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    };
    std::vector<Eigen::Vector3d> p;
    for (size_t i = 0; i < n; ++i) {
        const double x = u(-3, 3), y = u(-2, 2), z = u(0, 1);
        p.emplace_back(x, y, z);
    }
    return p;
}

TEST(Umeyama, RecoversAKnownSim3) {
    const Sim3 truth(
        Eigen::Quaterniond(Eigen::AngleAxisd(2.1, Eigen::Vector3d(1, -2, 0.5).normalized())),
        Eigen::Vector3d(4, -1, 2.5), 0.37);
    const auto from = cloud(40, 1);
    std::vector<Eigen::Vector3d> to;
    for (const auto& p : from) to.push_back(truth * p);
    auto S = alignUmeyama(from, to, true);
    ASSERT_TRUE(S.ok());
    EXPECT_NEAR(S->scale(), 0.37, 1e-12);
    EXPECT_NEAR(S->rotation().angularDistance(truth.rotation()), 0.0, 1e-12);
    EXPECT_NEAR((S->translation() - truth.translation()).norm(), 0.0, 1e-11);
}

TEST(Umeyama, RigidOptionKeepsUnitScale) {
    const SE3 truth(Eigen::Quaterniond(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ())),
                    Eigen::Vector3d(1, 2, 3));
    const auto from = cloud(10, 2);
    std::vector<Eigen::Vector3d> to;
    for (const auto& p : from) to.push_back(truth * p);
    auto S = alignUmeyama(from, to, false);
    ASSERT_TRUE(S.ok());
    EXPECT_DOUBLE_EQ(S->scale(), 1.0);
    EXPECT_NEAR(S->rotation().angularDistance(truth.rotation()), 0.0, 1e-12);
    EXPECT_NEAR((S->translation() - truth.translation()).norm(), 0.0, 1e-12);
}

TEST(Umeyama, RejectsDegenerateInput) {
    std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    EXPECT_FALSE(alignUmeyama(line, line, true).ok());
    EXPECT_FALSE(alignUmeyama({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}, true).ok());
}

Trajectory circle(size_t n, double dt, double t0 = 100.0) {
    Trajectory t;
    for (size_t i = 0; i < n; ++i) {
        const double a = 0.05 * static_cast<double>(i);
        t.push_back({t0 + dt * static_cast<double>(i),
                     SE3(Eigen::Quaterniond::Identity(),
                         Eigen::Vector3d(2 * std::cos(a), std::sin(a), 0.1 * a))});
    }
    return t;
}

TEST(Ate, SimilarityTransformedEstimateHasZeroError) {
    const Trajectory gt = circle(200, 0.05);
    const Sim3 S(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())),
                 Eigen::Vector3d(1, 0, -2), 3.0);
    Trajectory est;
    for (size_t i = 0; i < gt.size(); i += 2)
        est.push_back(
            {gt[i].timestamp, SE3(Eigen::Quaterniond::Identity(), S * gt[i].Twc.translation())});
    auto r = computeAte(est, gt, AteOptions{});
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->matched, 100u);
    EXPECT_LT(r->rmse, 1e-12);
    EXPECT_NEAR(r->alignment.scale(), 1.0 / 3.0, 1e-12);
    EXPECT_EQ(r->referenceFrames, 200u);
    EXPECT_EQ(r->coveredFrames, 100u);
    EXPECT_DOUBLE_EQ(r->coverage, 0.5);
    // Rigid alignment cannot undo the scale.
    AteOptions se3;
    se3.withScale = false;
    auto rigid = computeAte(est, gt, se3);
    ASSERT_TRUE(rigid.ok());
    EXPECT_GT(rigid->rmse, 0.5);
}

TEST(Ate, InterpolatesBetweenCloseSamplesOnly) {
    // Ground truth at 200 Hz with a gap; estimate at stamps between samples.
    Trajectory gt = circle(400, 0.005);
    gt.erase(gt.begin() + 200, gt.begin() + 210);  // a 55 ms gap
    Trajectory est;
    for (double t = 100.0025; t < 101.99; t += 0.05)
        est.push_back({t, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero())});
    // Estimate positions = linear interpolation of ground truth, so after
    // alignment the error is exactly zero.
    for (auto& e : est) {
        auto it = std::lower_bound(gt.begin(), gt.end(), e.timestamp,
                                   [](const StampedPose& p, double t) { return p.timestamp < t; });
        const auto& g1 = *it;
        const auto& g0 = *(it - 1);
        const double a = (e.timestamp - g0.timestamp) / (g1.timestamp - g0.timestamp);
        e.Twc.translation() = (1 - a) * g0.Twc.translation() + a * g1.Twc.translation();
    }
    auto r = computeAte(est, gt, AteOptions{});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->matched, est.size() - 1);  // the stamp inside the gap is dropped
    EXPECT_LT(r->rmse, 1e-12);
    EXPECT_EQ(r->coveredFrames, 0u);  // no estimate within 1 ms of a 200 Hz sample
}

TEST(Ate, StatisticsFollowTheReferenceScript) {
    // Each ground-truth point appears twice, and the estimate puts the two
    // copies +-e away from it: any rigid motion other than the identity only
    // adds error, so the residuals are exactly the e's.
    const Eigen::Vector3d points[] = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    const Eigen::Vector3d offsets[] = {{0.1, 0, 0}, {0, 0.3, 0}, {0, 0, 0.2}};
    Trajectory gt, est;
    for (int k = 0; k < 3; ++k)
        for (int sign : {1, -1}) {
            const double t = static_cast<double>(gt.size());
            gt.push_back({t, SE3(Eigen::Quaterniond::Identity(), points[k])});
            est.push_back({t, SE3(Eigen::Quaterniond::Identity(), points[k] + sign * offsets[k])});
        }
    AteOptions o;
    o.withScale = false;
    auto r = computeAte(est, gt, o);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r->max, 0.3, 1e-9);
    EXPECT_NEAR(r->mean, 0.2, 1e-9);
    EXPECT_NEAR(r->rmse, std::sqrt((0.01 + 0.09 + 0.04) / 3), 1e-9);
    EXPECT_NEAR(r->median, 0.2, 1e-9);  // sorted[n / 2] of {.1 .1 .2 .2 .3 .3}
    EXPECT_NEAR(r->alignment.translation().norm(), 0.0, 1e-9);
}

TEST(Ate, TooFewMatchesIsAnError) {
    const Trajectory gt = circle(10, 0.05);
    Trajectory est = {{500.0, SE3()}, {501.0, SE3()}};
    auto r = computeAte(est, gt, AteOptions{});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("too few matched poses: 0 of 2"), std::string::npos);
}

}  // namespace
}  // namespace slam
