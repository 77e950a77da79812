#include "slam/solve/epipolar.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

TEST(Epipolar, TrueMatchesLieOnTheirLines) {
    std::mt19937_64 rng(3);
    const Eigen::Matrix3d K1 = test::intrinsics();
    Eigen::Matrix3d K2 = K1;
    K2(0, 0) = 450;  // different cameras must work too
    const SE3 T1w = test::pose(0.1, 0.0, -0.05, Eigen::Vector3d(0.3, -0.1, 0.2));
    const SE3 T2w = test::pose(0.05, 0.2, 0.01, Eigen::Vector3d(-0.4, 0.0, 0.1));
    const Eigen::Matrix3d F12 = fundamentalFromPoses(T1w, T2w, K1, K2);
    for (const Eigen::Vector3d& Xc : test::pointsInView(rng, 50, 2, 8)) {
        const Eigen::Vector3d Xw = T1w.inverse() * Xc;
        const Eigen::Vector2d x1 = test::project(K1, T1w * Xw);
        const Eigen::Vector2d x2 = test::project(K2, T2w * Xw);
        EXPECT_LT(epipolarDistance2(F12, x1, x2), 1e-16 * 1e6);
        EXPECT_NEAR(x1.homogeneous().dot(F12 * x2.homogeneous()), 0.0, 1e-9);
    }
}

TEST(Epipolar, DistanceIsPerpendicularPixels) {
    // Pure sideways translation: epipolar lines are the image rows, so a
    // vertical offset of d pixels is a squared distance of d^2.
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T1w;
    const SE3 T2w(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1, 0, 0));
    const Eigen::Matrix3d F12 = fundamentalFromPoses(T1w, T2w, K, K);
    const Eigen::Vector2d x1(100, 200);
    EXPECT_NEAR(epipolarDistance2(F12, x1, Eigen::Vector2d(40, 203)), 9.0, 1e-9);
    EXPECT_NEAR(epipolarDistance2(F12, x1, Eigen::Vector2d(500, 200)), 0.0, 1e-9);
}

TEST(Epipolar, EpipoleIsTheOtherCentre) {
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T1w;
    const SE3 T2w(Eigen::Matrix3d::Identity(),
                  Eigen::Vector3d(0, 0, 2));  // camera 2 behind camera 1
    Eigen::Vector2d e;
    ASSERT_TRUE(epipoleInView2(T1w, T2w, K, e));
    EXPECT_NEAR((e - Eigen::Vector2d(320, 240)).norm(), 0.0, 1e-9);
    const SE3 ahead(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -2));
    EXPECT_FALSE(epipoleInView2(T1w, ahead, K, e));
}

}  // namespace
}  // namespace slam
