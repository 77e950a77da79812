#include "slam/solve/triangulation.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

TEST(Triangulation, ExactInPixelAndNormalisedCoordinates) {
    std::mt19937_64 rng(1);
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T1w = test::pose(0.05, -0.1, 0.02, Eigen::Vector3d(0.1, 0, 0));
    const SE3 T2w = test::pose(-0.02, 0.15, 0.0, Eigen::Vector3d(-0.6, 0.1, 0.05));
    const ProjectionMatrix P1 = projectionMatrix(K, T1w), P2 = projectionMatrix(K, T2w);
    const ProjectionMatrix N1 = projectionMatrix(Eigen::Matrix3d::Identity(), T1w);
    const ProjectionMatrix N2 = projectionMatrix(Eigen::Matrix3d::Identity(), T2w);
    for (const Eigen::Vector3d& Xc : test::pointsInView(rng, 100, 2, 10)) {
        const Eigen::Vector3d Xw = T1w.inverse() * Xc;
        const Eigen::Vector3d c1 = T1w * Xw, c2 = T2w * Xw;
        auto X = triangulateLinear(P1, P2, test::project(K, c1), test::project(K, c2));
        ASSERT_TRUE(X);
        EXPECT_LT((*X - Xw).norm(), 1e-8 * Xw.norm());
        auto Xn = triangulateLinear(N1, N2, c1.hnormalized(), c2.hnormalized());
        ASSERT_TRUE(Xn);
        EXPECT_LT((*Xn - Xw).norm(), 1e-8 * Xw.norm());
    }
}

TEST(Triangulation, NoisyAccuracyFollowsDepthOverBaseline) {
    // With 0.5 px noise, baseline 0.5 and depth <= 5 the expected depth
    // error is about z^2 / (f b) * sigma = 25 / 250 * 0.5 = 0.05.
    std::mt19937_64 rng(2);
    std::normal_distribution<double> noise(0, 0.5);
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T2w = test::pose(0, 0.02, 0, Eigen::Vector3d(-0.5, 0, 0));
    const ProjectionMatrix P1 = projectionMatrix(K, SE3()), P2 = projectionMatrix(K, T2w);
    double sum = 0;
    int n = 0;
    for (const Eigen::Vector3d& X : test::pointsInView(rng, 300, 3, 5)) {
        const Eigen::Vector2d a = test::project(K, X) + Eigen::Vector2d(noise(rng), noise(rng));
        const Eigen::Vector2d b =
            test::project(K, T2w * X) + Eigen::Vector2d(noise(rng), noise(rng));
        auto Xt = triangulateLinear(P1, P2, a, b);
        ASSERT_TRUE(Xt);
        sum += (*Xt - X).norm();
        ++n;
    }
    const double mean = sum / n;
    EXPECT_LT(mean, 0.06);
    EXPECT_GT(mean, 0.001);  // noise did reach the solver
}

TEST(Triangulation, NearParallelRaysAreFlaggedByParallax) {
    // A 1 mm baseline at 10 m: the DLT still returns a point, and the
    // parallax cosine is what tells the caller not to trust its depth.
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T2w(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.001, 0, 0));
    const ProjectionMatrix P1 = projectionMatrix(K, SE3()), P2 = projectionMatrix(K, T2w);
    const Eigen::Vector3d X(0.5, -0.2, 10.0);
    const auto Xt = triangulateLinear(P1, P2, test::project(K, X), test::project(K, T2w * X));
    ASSERT_TRUE(Xt);
    EXPECT_GT(parallaxCosine(*Xt, Eigen::Vector3d::Zero(), T2w.centre()), 0.99998);
}

TEST(Triangulation, ParallaxCosineAndReprojection) {
    const Eigen::Vector3d X(0, 0, 1);
    const Eigen::Vector3d c1(-1, 0, 0), c2(1, 0, 0);
    EXPECT_NEAR(parallaxCosine(X, c1, c2), 0.0, 1e-12);  // rays at 90 degrees
    EXPECT_NEAR(parallaxCosine(X, c1, c1), 1.0, 1e-12);

    const Eigen::Matrix3d K = test::intrinsics();
    const Eigen::Vector3d Xc(0.2, -0.1, 2.0);
    const Eigen::Vector2d uv = test::project(K, Xc);
    EXPECT_NEAR(reprojectionError2(Xc, uv + Eigen::Vector2d(3, 4), K), 25.0, 1e-9);
    EXPECT_TRUE(std::isinf(reprojectionError2(Eigen::Vector3d(0, 0, -1), uv, K)));
    EXPECT_TRUE(reprojectionConsistent(Xc, uv + Eigen::Vector2d(1, 1), K, 1.0));
    EXPECT_FALSE(reprojectionConsistent(Xc, uv + Eigen::Vector2d(2, 2), K, 1.0));  // 8 > 5.991
    EXPECT_TRUE(reprojectionConsistent(Xc, uv + Eigen::Vector2d(2, 2), K, 4.0));   // level sigma 2
}

}  // namespace
}  // namespace slam
