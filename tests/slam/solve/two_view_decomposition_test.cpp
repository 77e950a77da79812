// The decompositions behind reconstructTwoView, on exact models.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "two_view_models.h"
#include "two_view_motion.h"

namespace slam {
namespace {

bool containsMotion(const std::vector<detail::MotionHypothesis>& hs, const SE3& T21,
                    double tolDeg) {
    for (const auto& h : hs) {
        if (test::rotationErrorDeg(h.R21, T21.rotationMatrix()) < tolDeg &&
            test::angleDeg(h.t21, T21.translation()) < tolDeg)
            return true;
    }
    return false;
}

TEST(TwoViewDecomposition, HomographyYieldsTheTrueMotionAmongEight) {
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T21 = test::pose(0.1, -0.2, 0.05, Eigen::Vector3d(0.4, -0.3, 0.2));
    const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.3, 1).normalized();
    const double d = 4.0;  // plane n . X1 = d
    const Eigen::Matrix3d H21 = K * (T21.rotationMatrix() + T21.translation() * n.transpose() / d) *
                                K.inverse() * 3.7;  // any scale
    const auto hs = detail::decomposeHomography(H21, K);
    ASSERT_EQ(hs.size(), 8u);
    EXPECT_TRUE(containsMotion(hs, T21, 1e-6));
    for (const auto& h : hs) EXPECT_NEAR(h.R21.determinant(), 1.0, 1e-9);
}

TEST(TwoViewDecomposition, RotationOnlyHomographyHasNoDecomposition) {
    const Eigen::Matrix3d K = test::intrinsics();
    const Eigen::Matrix3d R = test::pose(0.1, -0.2, 0.05, Eigen::Vector3d::Zero()).rotationMatrix();
    EXPECT_TRUE(detail::decomposeHomography(K * R * K.inverse(), K).empty());
}

TEST(TwoViewDecomposition, EssentialYieldsTheTrueMotionAmongFour) {
    const SE3 T21 = test::pose(-0.05, 0.3, 0.1, Eigen::Vector3d(1.0, 0.2, -0.3));
    const Eigen::Matrix3d E21 = skew(T21.translation()) * T21.rotationMatrix();
    const auto hs = detail::decomposeEssential(E21 * -2.0);
    ASSERT_EQ(hs.size(), 4u);
    EXPECT_TRUE(containsMotion(hs, T21, 1e-6));
}

TEST(TwoViewDecomposition, MinimalSolversReproduceExactModels) {
    std::mt19937_64 rng(5);
    const Eigen::Matrix3d K = test::intrinsics();
    const SE3 T21 = test::pose(0.02, -0.1, 0.03, Eigen::Vector3d(-0.7, 0.1, 0.2));
    std::vector<Eigen::Vector2d> p1, p2;
    for (const auto& X : test::pointsInView(rng, 8, 3, 9)) {
        p1.push_back(test::project(K, X));
        p2.push_back(test::project(K, T21 * X));
    }
    const detail::MinimalSet all{0, 1, 2, 3, 4, 5, 6, 7};
    const Eigen::Matrix3d F = detail::fundamentalEightPoint(p1, p2, all);
    for (size_t i = 0; i < p1.size(); ++i)
        EXPECT_NEAR(p2[i].homogeneous().dot(F * p1[i].homogeneous()) / F.norm(), 0.0, 1e-9);
    std::vector<char> inliers;
    EXPECT_GT(detail::scoreFundamental(F, p1, p2, 1.0, inliers), 2 * 8 * 5.99);
    EXPECT_EQ(std::count(inliers.begin(), inliers.end(), 1), 8);
}

}  // namespace
}  // namespace slam
