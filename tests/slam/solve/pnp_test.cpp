#include "slam/solve/pnp.h"

#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

struct PnpScene {
    std::vector<Eigen::Vector3d> world;
    std::vector<Eigen::Vector2d> px;
    std::vector<char> outlier;
    SE3 Tcw;
};

PnpScene makeScene(uint64_t seed, int n, double outlierRatio, double noisePx) {
    std::mt19937_64 rng(seed);
    PnpScene s;
    s.Tcw = test::pose(0.2, -0.4, 0.1, Eigen::Vector3d(0.5, -0.2, 1.0));
    const Eigen::Matrix3d K = test::intrinsics();
    std::normal_distribution<double> noise(0, noisePx);
    std::uniform_real_distribution<double> unit(0, 1), u(0, 640), v(0, 480);
    const SE3 Twc = s.Tcw.inverse();
    for (const Eigen::Vector3d& Xc : test::pointsInView(rng, n, 2, 15)) {
        s.world.push_back(Twc * Xc);
        const bool out = unit(rng) < outlierRatio;
        s.outlier.push_back(out ? 1 : 0);
        s.px.push_back(
            out ? Eigen::Vector2d(u(rng), v(rng))
                : Eigen::Vector2d(test::project(K, Xc) + Eigen::Vector2d(noise(rng), noise(rng))));
    }
    return s;
}

TEST(Pnp, RecoversPoseWithThirtyPercentOutliers) {
    const PnpScene s = makeScene(30, 300, 0.3, 0.5);
    const auto r = solvePnpRansac(s.world, s.px, test::intrinsics(), 3.0, 300, 0.999, 1);
    ASSERT_TRUE(r);
    EXPECT_LT(test::rotationErrorDeg(r->Tcw.rotationMatrix(), s.Tcw.rotationMatrix()), 0.1);
    EXPECT_LT((r->Tcw.centre() - s.Tcw.centre()).norm(), 0.02);
    int trueIn = 0, falseIn = 0;
    for (int i : r->inliers) (s.outlier[static_cast<size_t>(i)] ? falseIn : trueIn)++;
    const auto nIn = std::count(s.outlier.begin(), s.outlier.end(), 0);
    EXPECT_GE(trueIn, 0.97 * static_cast<double>(nIn));
    EXPECT_LE(falseIn, 3);  // a random pixel may land within 3 px by chance
    EXPECT_TRUE(std::is_sorted(r->inliers.begin(), r->inliers.end()));
}

TEST(Pnp, DeterministicForASeedAndCorrectForOthers) {
    const PnpScene s = makeScene(31, 200, 0.3, 1.0);
    const auto a = solvePnpRansac(s.world, s.px, test::intrinsics(), 4.0, 200, 0.99, 5);
    const auto b = solvePnpRansac(s.world, s.px, test::intrinsics(), 4.0, 200, 0.99, 5);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(std::memcmp(a->Tcw.rotation().coeffs().data(), b->Tcw.rotation().coeffs().data(),
                          4 * sizeof(double)),
              0);
    EXPECT_EQ(
        std::memcmp(a->Tcw.translation().data(), b->Tcw.translation().data(), 3 * sizeof(double)),
        0);
    EXPECT_EQ(a->inliers, b->inliers);
    for (uint64_t seed = 100; seed < 105; ++seed) {
        const auto c = solvePnpRansac(s.world, s.px, test::intrinsics(), 4.0, 200, 0.99, seed);
        ASSERT_TRUE(c);
        EXPECT_LT(test::rotationErrorDeg(c->Tcw.rotationMatrix(), s.Tcw.rotationMatrix()), 0.2);
    }
}

TEST(Pnp, RejectsDegenerateInput) {
    const PnpScene s = makeScene(32, 3, 0.0, 0.0);
    EXPECT_FALSE(solvePnpRansac(s.world, s.px, test::intrinsics(), 3.0, 100, 0.99, 0));
    const PnpScene t = makeScene(33, 50, 0.0, 0.0);
    std::vector<Eigen::Vector2d> shorter(t.px.begin(), t.px.end() - 1);
    EXPECT_FALSE(solvePnpRansac(t.world, shorter, test::intrinsics(), 3.0, 100, 0.99, 0));
    // All correspondences wrong: no pose explains them.
    const PnpScene u = makeScene(34, 60, 1.0, 0.0);
    const auto r = solvePnpRansac(u.world, u.px, test::intrinsics(), 1.0, 100, 0.99, 0);
    if (r) {
        EXPECT_LT(r->inliers.size(), 12u);
    }
}

}  // namespace
}  // namespace slam
