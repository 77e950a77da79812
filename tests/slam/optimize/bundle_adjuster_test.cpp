#include "slam/optimize/bundle_adjuster.h"

#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "kpn/log.h"

#include "synthetic.h"

namespace slam {
namespace {

struct BAScene {
    std::vector<SE3> truePoses;
    std::vector<Eigen::Vector3d> truePoints;
    std::vector<BAPose> poses;
    std::vector<BAPoint> points;
    std::vector<BAObservation> obs;
    std::vector<char> injected;
};

// nPoses keyframes on a sideways arc looking at a point cloud; the first
// nFixed fixed (monocular gauge: 7 dof, so two poses pin rotation,
// translation and scale; one leaves the scale free). Estimates perturbed,
// observations noisy, some gross outliers.
BAScene makeScene(uint64_t seed, int nPoses, int nPoints, double outlierRatio, int nFixed = 2) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 1.0);
    std::uniform_real_distribution<double> unit(0, 1), angle(0, 2 * M_PI);
    const Eigen::Matrix3d K = test::intrinsics();
    BAScene s;
    for (int i = 0; i < nPoses; ++i) {
        const double x = 0.25 * i;
        // Camera centre (x, 0, 0), yawing slightly towards the cloud centre.
        const SE3 Twc = test::pose(0, -0.02 * i, 0, Eigen::Vector3d(x, 0.02 * std::sin(i), 0));
        s.truePoses.push_back(Twc.inverse());
    }
    const double span = 0.25 * (nPoses - 1);
    std::uniform_real_distribution<double> px(-6, span + 6), py(-3.5, 3.5), pz(6, 14);
    for (int j = 0; j < nPoints; ++j) s.truePoints.emplace_back(px(rng), py(rng), pz(rng));

    for (int i = 0; i < nPoses; ++i) {
        Eigen::Matrix<double, 6, 1> xi;
        xi << noise(rng), noise(rng), noise(rng), noise(rng), noise(rng), noise(rng);
        xi.head<3>() *= 0.01;  // ~0.6 degrees
        xi.tail<3>() *= 0.05;  // 5 cm
        const bool fixed = i < nFixed;
        s.poses.push_back({fixed ? s.truePoses[static_cast<size_t>(i)]
                                 : SE3::exp(xi) * s.truePoses[static_cast<size_t>(i)],
                           fixed});
    }
    for (const auto& X : s.truePoints)
        s.points.push_back({X + 0.15 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), false});

    for (int j = 0; j < nPoints; ++j) {
        for (int i = 0; i < nPoses; ++i) {
            const Eigen::Vector3d Xc =
                s.truePoses[static_cast<size_t>(i)] * s.truePoints[static_cast<size_t>(j)];
            if (Xc.z() <= 0) continue;
            Eigen::Vector2d uv = test::project(K, Xc);
            if (!test::inImage(uv)) continue;
            uv += 0.5 * Eigen::Vector2d(noise(rng), noise(rng));
            const bool out = unit(rng) < outlierRatio;
            if (out) {
                const double a = angle(rng);
                uv += (20 + 20 * unit(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a));
            }
            s.obs.push_back({i, j, uv, 1.0 / 0.25 /* sigma 0.5 px */});
            s.injected.push_back(out ? 1 : 0);
        }
    }
    return s;
}

double inlierChi2(const BAScene& s, const std::vector<BAPose>& poses,
                  const std::vector<BAPoint>& points) {
    const Eigen::Matrix3d K = test::intrinsics();
    double sum = 0;
    for (size_t k = 0; k < s.obs.size(); ++k) {
        if (s.injected[k]) continue;
        const auto& o = s.obs[k];
        const Eigen::Vector3d Xc =
            poses[static_cast<size_t>(o.pose)].Tcw * points[static_cast<size_t>(o.point)].Xw;
        sum += (test::project(K, Xc) - o.uv).squaredNorm() * o.invSigma2;
    }
    return sum;
}

TEST(BundleAdjuster, ConvergesAndFlagsOutliers) {
    BAScene s = makeScene(60, 10, 2000, 0.02);
    ASSERT_GT(s.obs.size(), 12000u);
    ASSERT_LT(s.obs.size(), 18000u);
    double pointErrBefore = 0;
    for (size_t j = 0; j < s.points.size(); ++j)
        pointErrBefore += (s.points[j].Xw - s.truePoints[j]).norm();
    const double chi2Before = inlierChi2(s, s.poses, s.points);
    const BAResult r = bundleAdjust(s.poses, s.points, s.obs, test::intrinsics(), BAOptions{});
    EXPECT_FALSE(r.aborted);
    EXPECT_LT(r.finalCost, r.initialCost);
    const double chi2After = inlierChi2(s, s.poses, s.points);
    EXPECT_LT(chi2After, 0.01 * chi2Before);
    // About the noise floor: chi2 per inlier observation ~ 2 (2 dof).
    EXPECT_LT(chi2After / static_cast<double>(s.obs.size()), 2.5);

    for (size_t i = 0; i < s.poses.size(); ++i) {
        EXPECT_LT(test::rotationErrorDeg(s.poses[i].Tcw.rotationMatrix(),
                                         s.truePoses[i].rotationMatrix()),
                  0.05)
            << "pose " << i;
        EXPECT_LT((s.poses[i].Tcw.centre() - s.truePoses[i].centre()).norm(), 0.01) << "pose " << i;
    }
    EXPECT_EQ(s.poses[0].Tcw.translation(), s.truePoses[0].translation());  // fixed stays put
    double pointErr = 0;
    for (size_t j = 0; j < s.points.size(); ++j)
        pointErr += (s.points[j].Xw - s.truePoints[j]).norm();
    // Far points keep a depth error of about z^2 / (f b) * sigma ~ 5 cm: the
    // noise floor, not a convergence failure.
    EXPECT_LT(pointErr, 0.5 * pointErrBefore);

    int caught = 0, falseAlarm = 0, injected = 0;
    for (size_t k = 0; k < s.obs.size(); ++k) {
        injected += s.injected[k];
        if (r.outlierObservation[k]) (s.injected[k] ? caught : falseAlarm)++;
    }
    EXPECT_GE(caught, 0.95 * injected);
    EXPECT_LT(falseAlarm, 0.08 * static_cast<double>(s.obs.size()));
}

// The process-wide count a stopping slamd watches moves by each iteration,
// both passes' and those of a concurrent adjustment alike.
TEST(BundleAdjuster, EveryIterationIsCountedForWhoeverWatchesProgress) {
    BAScene a = makeScene(62, 6, 400, 0.05);
    const uint64_t before = bundleAdjustIterations();
    const BAResult r = bundleAdjust(a.poses, a.points, a.obs, test::intrinsics(), BAOptions{});
    ASSERT_GT(r.iterations, 2);
    EXPECT_EQ(bundleAdjustIterations() - before, static_cast<uint64_t>(r.iterations));
    // Two at once on two threads: none lost.
    BAScene b = makeScene(63, 6, 400, 0.05), c = makeScene(64, 6, 400, 0.05);
    BAResult rb, rc;
    const uint64_t before2 = bundleAdjustIterations();
    std::thread other([&] { rc = bundleAdjust(c.poses, c.points, c.obs, test::intrinsics(), BAOptions{}); });
    rb = bundleAdjust(b.poses, b.points, b.obs, test::intrinsics(), BAOptions{});
    other.join();
    EXPECT_EQ(bundleAdjustIterations() - before2, static_cast<uint64_t>(rb.iterations + rc.iterations));
}

TEST(BundleAdjuster, DeterministicBitForBit) {
    BAScene a = makeScene(61, 6, 400, 0.05);
    BAScene b = makeScene(61, 6, 400, 0.05);
    const BAResult ra = bundleAdjust(a.poses, a.points, a.obs, test::intrinsics(), BAOptions{});
    const BAResult rb = bundleAdjust(b.poses, b.points, b.obs, test::intrinsics(), BAOptions{});
    EXPECT_EQ(ra.outlierObservation, rb.outlierObservation);
    EXPECT_EQ(ra.finalCost, rb.finalCost);
    for (size_t i = 0; i < a.poses.size(); ++i) {
        EXPECT_EQ(std::memcmp(a.poses[i].Tcw.translation().data(),
                              b.poses[i].Tcw.translation().data(), 24),
                  0);
        EXPECT_EQ(std::memcmp(a.poses[i].Tcw.rotation().coeffs().data(),
                              b.poses[i].Tcw.rotation().coeffs().data(), 32),
                  0);
    }
    for (size_t j = 0; j < a.points.size(); ++j)
        EXPECT_EQ(std::memcmp(a.points[j].Xw.data(), b.points[j].Xw.data(), 24), 0);
}

TEST(BundleAdjuster, CancelStopsWithoutTouchingTheMap) {
    BAScene s = makeScene(62, 5, 300, 0.0);
    const std::vector<BAPose> before = s.poses;
    std::atomic<bool> cancel{true};
    BAOptions options;
    options.cancel = &cancel;
    const BAResult r = bundleAdjust(s.poses, s.points, s.obs, test::intrinsics(), options);
    EXPECT_TRUE(r.aborted);
    for (size_t i = 0; i < s.poses.size(); ++i)
        EXPECT_EQ(s.poses[i].Tcw.translation(), before[i].Tcw.translation());
    // Not raised: the same flag pointer runs to completion.
    cancel = false;
    const BAResult full = bundleAdjust(s.poses, s.points, s.obs, test::intrinsics(), options);
    EXPECT_FALSE(full.aborted);
    EXPECT_LT(full.finalCost, full.initialCost);
}

TEST(BundleAdjuster, FixedPointsStayAndBadIndexThrows) {
    BAScene s = makeScene(63, 4, 200, 0.0);
    s.points[5].fixed = true;
    const Eigen::Vector3d p5 = s.points[5].Xw;
    bundleAdjust(s.poses, s.points, s.obs, test::intrinsics(), BAOptions{});
    EXPECT_EQ(s.points[5].Xw, p5);
    std::vector<BAObservation> bad = s.obs;
    bad[3].point = 100000;
    EXPECT_THROW(bundleAdjust(s.poses, s.points, bad, test::intrinsics(), BAOptions{}),
                 std::invalid_argument);
}

double meanSquaredFreeCentreDistance(const std::vector<BAPose>& poses, const Eigen::Vector3d& origin) {
    double sum = 0;
    int n = 0;
    for (const auto& p : poses) {
        if (p.fixed) continue;
        sum += (p.Tcw.centre() - origin).squaredNorm();
        ++n;
    }
    return sum / n;
}

TEST(BundleAdjuster, OneFixedPoseHoldsTheScaleGaugeAtTheSameCost) {
    // Only pose 0 fixed: scaling the free centres and the points about its
    // centre changes no residual, and the solver drifts along that direction.
    BAScene held = makeScene(65, 8, 600, 0.02, 1);
    BAScene free = makeScene(65, 8, 600, 0.02, 1);
    const Eigen::Vector3d origin = held.poses[0].Tcw.centre();
    const double before = meanSquaredFreeCentreDistance(held.poses, origin);
    BAOptions off;
    off.holdGaugeScale = false;
    const BAResult rf = bundleAdjust(free.poses, free.points, free.obs, test::intrinsics(), off);
    const BAResult rh = bundleAdjust(held.poses, held.points, held.obs, test::intrinsics(), BAOptions{});
    EXPECT_EQ(rf.gaugeScale, 1.0);
    EXPECT_NE(rh.gaugeScale, 1.0);  // the solver did move the scale
    EXPECT_NEAR(meanSquaredFreeCentreDistance(held.poses, origin), before, 1e-9 * before);
    EXPECT_NEAR(meanSquaredFreeCentreDistance(free.poses, origin), before / (rh.gaugeScale * rh.gaugeScale),
                1e-9 * before);
    // The same solve, scaled afterwards: the same outliers and residuals.
    EXPECT_EQ(rf.outlierObservation, rh.outlierObservation);
    const double chi2Free = inlierChi2(free, free.poses, free.points);
    EXPECT_NEAR(inlierChi2(held, held.poses, held.points), chi2Free, 1e-6 * chi2Free);
    std::vector<char> observed(held.points.size(), 0);
    for (const auto& o : held.obs) observed[static_cast<size_t>(o.point)] = 1;
    for (size_t j = 0; j < held.points.size(); ++j) {
        if (!observed[j]) {  // outside every view: left alone by both
            EXPECT_EQ(held.points[j].Xw, free.points[j].Xw) << "point " << j;
            continue;
        }
        const Eigen::Vector3d expect = origin + rh.gaugeScale * (free.points[j].Xw - origin);
        EXPECT_LT((held.points[j].Xw - expect).norm(), 1e-9) << "point " << j;
    }
}

TEST(BundleAdjuster, TwoFixedPosesPinTheScaleAndNothingIsHeld) {
    BAScene a = makeScene(66, 6, 400, 0.02);
    BAScene b = makeScene(66, 6, 400, 0.02);
    BAOptions off;
    off.holdGaugeScale = false;
    const BAResult ra = bundleAdjust(a.poses, a.points, a.obs, test::intrinsics(), BAOptions{});
    bundleAdjust(b.poses, b.points, b.obs, test::intrinsics(), off);
    EXPECT_EQ(ra.gaugeScale, 1.0);
    for (size_t i = 0; i < a.poses.size(); ++i)
        EXPECT_EQ(a.poses[i].Tcw.translation(), b.poses[i].Tcw.translation()) << "pose " << i;
    for (size_t j = 0; j < a.points.size(); ++j) EXPECT_EQ(a.points[j].Xw, b.points[j].Xw) << "point " << j;
}

TEST(BundleAdjuster, TimingPrintout) {
    BAScene s = makeScene(64, 10, 2000, 0.02);
    kpn::log::setLevel(kpn::log::Level::Debug);  // the adjuster's own phase breakdown
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = test::threadCpuMs();
    const BAResult r = bundleAdjust(s.poses, s.points, s.obs, test::intrinsics(), BAOptions{});
    const double cpu = test::threadCpuMs() - c0;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[timing] bundleAdjust, " << s.poses.size() << " keyframes, " << s.points.size()
              << " points, " << s.obs.size() << " observations: " << ms << " ms wall, " << cpu
              << " ms thread CPU (" << r.iterations << " iterations)\n";
    kpn::log::setLevel(kpn::log::Level::Info);
    SUCCEED();
}

}  // namespace
}  // namespace slam
