#include <climits>

#include <gtest/gtest.h>

#include "slam/match/descriptor.h"
#include "slam/match/orb_matcher.h"
#include "two_view_fixture.h"

namespace slam {
namespace {

// The best feature that satisfies every rule of fuse(), by brute force.
FuseMatch bruteFuse(const ProjectionQuery& q, const test::TwoViews& v, const OrbExtractor& orb) {
    FuseMatch best;
    int bestDist = INT_MAX;
    const float r = q.radius * orb.scaleFactors()[static_cast<size_t>(q.predictedLevel)];
    for (size_t i = 0; i < v.kps2.size(); ++i) {
        const cv::KeyPoint& kp = v.kps2[i];
        if (kp.octave < q.predictedLevel - 1 || kp.octave > q.predictedLevel) continue;
        const float ex = q.uv.x() - kp.pt.x, ey = q.uv.y() - kp.pt.y;
        if (std::fabs(ex) >= r || std::fabs(ey) >= r) continue;
        if ((ex * ex + ey * ey) * orb.invLevelSigma2()[static_cast<size_t>(kp.octave)] > 5.99f)
            continue;
        const int d = descriptorDistance(q.descriptor, v.desc2.ptr<uint8_t>(static_cast<int>(i)));
        if (d < bestDist) {
            bestDist = d;
            best = {static_cast<int>(i), d};
        }
    }
    if (bestDist > TH_LOW) best = {};
    return best;
}

TEST(Fuse, FindsTheWarpedFeatureAndObeysEveryRule) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v = test::makeTwoViews(orb, test::similarity(5.0, 1.0, {-6, 3}, 0), 51);
    std::vector<ProjectionQuery> queries;
    cv::RNG rng(7);
    for (size_t i = 0; i < v.kps1.size(); ++i) {
        const cv::Point2f p = test::apply(v.H, v.kps1[i].pt);
        // Half of the queries predicted badly: 3 px is over the chi-square
        // gate (9 > 5.99) at level 0, inside it from level 2 on (9 / 1.44^2).
        const float off = i % 2 ? 3.0f : rng.uniform(-0.5f, 0.5f);
        queries.push_back({Eigen::Vector2f(p.x + off, p.y), v.kps1[i].octave, 3.0f,
                           v.desc1.ptr<uint8_t>(static_cast<int>(i))});
    }
    const std::vector<FuseMatch> result =
        fuse(queries, v.kps2, v.desc2, v.grid2, orb.invLevelSigma2(), &orb.scaleFactors());
    ASSERT_EQ(result.size(), queries.size());
    int found = 0, correct = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
        const FuseMatch expected = bruteFuse(queries[q], v, orb);
        ASSERT_EQ(result[q].index, expected.index) << "query " << q;
        ASSERT_EQ(result[q].distance, expected.distance) << "query " << q;
        if (result[q].index < 0) continue;
        ++found;
        correct += v.correct(q, static_cast<size_t>(result[q].index));
    }
    std::printf("fuse: %d of %zu queries found a feature, %d correct\n", found, queries.size(),
                correct);
    EXPECT_GE(found, 300);
    EXPECT_GE(correct, found * 95 / 100);
}

TEST(Fuse, NoCandidateGivesMinusOne) {
    cv::Mat desc(1, 32, CV_8U, cv::Scalar(0xFF));
    const std::vector<cv::KeyPoint> kps{cv::KeyPoint(cv::Point2f(50, 50), 31)};
    const FeatureGrid grid(kps, {0, 100, 0, 100});
    uint8_t zero[32] = {};
    const std::vector<float> inv{1.0f};
    // Too far in descriptor space (256 > TH_LOW), then too far in the image.
    auto r = fuse({{Eigen::Vector2f(50, 50), 0, 3.0f, zero}}, kps, desc, grid, inv);
    EXPECT_EQ(r[0].index, -1);
    EXPECT_EQ(r[0].distance, -1);
    r = fuse({{Eigen::Vector2f(60, 50), 0, 3.0f, desc.ptr<uint8_t>(0)}}, kps, desc, grid, inv);
    EXPECT_EQ(r[0].index, -1);
    r = fuse({{Eigen::Vector2f(51, 50), 0, 3.0f, desc.ptr<uint8_t>(0)}}, kps, desc, grid, inv);
    EXPECT_EQ(r[0].index, 0);
    EXPECT_EQ(r[0].distance, 0);
    // Chi-square gate: 2.4^2 = 5.76 passes, 2.5^2 = 6.25 does not.
    r = fuse({{Eigen::Vector2f(52.4f, 50), 0, 5.0f, desc.ptr<uint8_t>(0)}}, kps, desc, grid, inv);
    EXPECT_EQ(r[0].index, 0);
    r = fuse({{Eigen::Vector2f(52.5f, 50), 0, 5.0f, desc.ptr<uint8_t>(0)}}, kps, desc, grid, inv);
    EXPECT_EQ(r[0].index, -1);
}

}  // namespace
}  // namespace slam
