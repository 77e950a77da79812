#include "slam/solve/two_view.h"

#include <cstring>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

struct Accuracy {
    double rotDeg, transDeg, meanPointError;  // point error after fixing the scale
    int truePointsTriangulated, outliersTriangulated;
};

Accuracy evaluate(const TwoViewResult& r, const test::TwoViews& tv, const SE3& T21) {
    Accuracy a{test::rotationErrorDeg(r.T21.rotationMatrix(), T21.rotationMatrix()),
               test::angleDeg(r.T21.translation(), T21.translation()), 0, 0, 0};
    // Monocular: the reconstruction has |t| = 1, the truth |t| = baseline.
    const double scale = T21.translation().norm();
    double sum = 0;
    for (size_t i = 0; i < tv.truth.size(); ++i) {
        if (!r.triangulated[i]) continue;
        if (tv.outlier[i]) {
            ++a.outliersTriangulated;
            continue;
        }
        ++a.truePointsTriangulated;
        sum += (r.points[i] * scale - tv.truth[i]).norm() / tv.truth[i].norm();
    }
    a.meanPointError = a.truePointsTriangulated > 0 ? sum / a.truePointsTriangulated : 1e9;
    return a;
}

TEST(TwoView, GeneralSceneUsesFundamentalAndRecoversMotion) {
    std::mt19937_64 rng(10);
    const auto points = test::pointsInView(rng, 400, 3, 12);
    const SE3 T21 = test::pose(0.02, -0.06, 0.01, Eigen::Vector3d(-0.8, 0.1, 0.1));
    const test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.5, 0.1);
    const auto r =
        reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{});
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->usedHomography);
    EXPECT_LT(r->scoreH / (r->scoreH + r->scoreF), 0.40);
    const Accuracy a = evaluate(*r, tv, T21);
    EXPECT_LT(a.rotDeg, 0.2);
    EXPECT_LT(a.transDeg, 1.5);
    EXPECT_GT(a.truePointsTriangulated, 250);
    EXPECT_LE(a.outliersTriangulated, 2);
    EXPECT_LT(a.meanPointError, 0.03);
    EXPECT_EQ(r->nGood, a.truePointsTriangulated + a.outliersTriangulated);
    EXPECT_GT(r->parallaxDeg, 1.0);
    EXPECT_NEAR(r->T21.translation().norm(), 1.0, 1e-9);
}

TEST(TwoView, PlanarSceneUsesHomographyAndRecoversMotion) {
    std::mt19937_64 rng(11);
    // A tilted ground-like plane in front of camera 1, seen with enough
    // baseline that the plane's second decomposition is clearly worse (the
    // 0.75 uniqueness test): with a shallower tilt and half the baseline it
    // scored 243 of 332 against a bound of 249, and FMA rounding on armhf
    // tipped it over.
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& ray : test::pointsInView(rng, 400, 1, 1)) {
        const Eigen::Vector3d n(0, -1.0, 1);  // plane n . X = 5
        points.push_back(ray * (5.0 / n.dot(ray)));
    }
    const SE3 T21 = test::pose(-0.03, 0.05, 0.02, Eigen::Vector3d(-1.0, 0.05, -0.1));
    const test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.5, 0.1);
    const auto r =
        reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{});
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->usedHomography);
    EXPECT_GT(r->scoreH / (r->scoreH + r->scoreF), 0.40);
    const Accuracy a = evaluate(*r, tv, T21);
    EXPECT_LT(a.rotDeg, 0.3);
    EXPECT_LT(a.transDeg, 2.0);
    EXPECT_GT(a.truePointsTriangulated, 250);
    EXPECT_LE(a.outliersTriangulated, 2);
    EXPECT_LT(a.meanPointError, 0.03);
}

TEST(TwoView, LowParallaxSceneSelectsHomography) {
    // 1 cm baseline at 5-8 m: parallax well below the noise, so the
    // homography explains the matches as well as F and wins the ratio.
    std::mt19937_64 rng(12);
    const auto points = test::pointsInView(rng, 400, 5, 8);
    const SE3 T21 = test::pose(0.0, 0.03, 0.0, Eigen::Vector3d(-0.01, 0, 0));
    const test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.7, 0.1);
    const auto choice = selectTwoViewModel(tv.kps1, tv.kps2, tv.matches12, TwoViewParams{});
    ASSERT_TRUE(choice);
    EXPECT_TRUE(choice->usedHomography);
    EXPECT_GT(choice->inliersH, 300);
    // ... and the reconstruction refuses the tiny parallax.
    EXPECT_FALSE(
        reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{}));
}

TEST(TwoView, PureRotationFails) {
    for (uint64_t seed : {20u, 21u, 22u}) {
        std::mt19937_64 rng(seed);
        const auto points = test::pointsInView(rng, 400, 3, 12);
        const SE3 T21 = test::pose(0.03, 0.08, -0.02, Eigen::Vector3d::Zero());
        const test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.5, 0.1);
        const auto choice = selectTwoViewModel(tv.kps1, tv.kps2, tv.matches12, TwoViewParams{});
        ASSERT_TRUE(choice);
        EXPECT_TRUE(choice->usedHomography);
        EXPECT_FALSE(
            reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{}))
            << "seed " << seed;
    }
}

TEST(TwoView, TooFewMatchesOrBadInputFail) {
    std::mt19937_64 rng(13);
    const auto points = test::pointsInView(rng, 7, 3, 12);
    const SE3 T21 = test::pose(0.0, -0.06, 0.0, Eigen::Vector3d(-0.8, 0.1, 0.1));
    test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.5, 0.0);
    EXPECT_FALSE(
        reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{}));
    // Enough matches but fewer than minTriangulated can ever give.
    const auto more = test::pointsInView(rng, 40, 3, 12);
    tv = test::makeTwoViews(rng, more, T21, 0.5, 0.0);
    EXPECT_FALSE(
        reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), TwoViewParams{}));
    // Out-of-range match indices are ignored, not dereferenced.
    std::vector<int> bad(tv.matches12.size(), 100000);
    EXPECT_FALSE(reconstructTwoView(tv.kps1, tv.kps2, bad, test::intrinsics(), TwoViewParams{}));
}

TEST(TwoView, DeterministicBitForBit) {
    std::mt19937_64 rng(14);
    const auto points = test::pointsInView(rng, 400, 3, 12);
    const SE3 T21 = test::pose(0.02, -0.06, 0.01, Eigen::Vector3d(-0.8, 0.1, 0.1));
    const test::TwoViews tv = test::makeTwoViews(rng, points, T21, 0.5, 0.2);
    TwoViewParams params;
    params.seed = 77;
    const auto a = reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), params);
    const auto b = reconstructTwoView(tv.kps1, tv.kps2, tv.matches12, test::intrinsics(), params);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(std::memcmp(a->T21.rotation().coeffs().data(), b->T21.rotation().coeffs().data(),
                          4 * sizeof(double)),
              0);
    EXPECT_EQ(
        std::memcmp(a->T21.translation().data(), b->T21.translation().data(), 3 * sizeof(double)),
        0);
    ASSERT_EQ(a->points.size(), b->points.size());
    EXPECT_EQ(
        std::memcmp(a->points.data(), b->points.data(), a->points.size() * sizeof(Eigen::Vector3d)),
        0);
    EXPECT_EQ(a->triangulated, b->triangulated);
    EXPECT_EQ(a->scoreH, b->scoreH);
    EXPECT_EQ(a->scoreF, b->scoreF);
}

}  // namespace
}  // namespace slam
