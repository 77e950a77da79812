#include <set>

#include <gtest/gtest.h>

#include "slam/match/orb_matcher.h"
#include "two_view_fixture.h"

namespace slam {
namespace {

// View-1 features as map points projected into view 2 with the true warp
// plus a small prediction error.
std::vector<ProjectionQuery> projectionQueries(const test::TwoViews& v, float radius) {
    std::vector<ProjectionQuery> q;
    cv::RNG rng(5);
    for (size_t i = 0; i < v.kps1.size(); ++i) {
        const cv::Point2f p = test::apply(v.H, v.kps1[i].pt);
        ProjectionQuery query;
        query.uv = Eigen::Vector2f(p.x + rng.uniform(-1.f, 1.f), p.y + rng.uniform(-1.f, 1.f));
        query.predictedLevel = v.kps1[i].octave;
        query.radius = radius;
        query.descriptor = v.desc1.ptr<uint8_t>(static_cast<int>(i));
        q.push_back(query);
    }
    return q;
}

TEST(SearchByProjection, MatchesAgreeWithTheWarp) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v =
        test::makeTwoViews(orb, test::similarity(10.0, 1.1, {-15, 9}, 1e-5), 41);
    const auto queries = projectionQueries(v, 4.0f);
    std::vector<int> match;
    const int n = searchByProjection(queries, v.kps2, v.desc2, v.grid2, {}, match, 0.8f, TH_HIGH,
                                     &orb.scaleFactors());
    ASSERT_EQ(match.size(), queries.size());
    int counted = 0, correct = 0;
    std::set<int> used;
    for (size_t q = 0; q < match.size(); ++q) {
        if (match[q] < 0) continue;
        ++counted;
        const cv::KeyPoint& kp = v.kps2[static_cast<size_t>(match[q])];
        EXPECT_LE(std::abs(kp.octave - queries[q].predictedLevel), 1);
        const float r = 4.0f * orb.scaleFactors()[static_cast<size_t>(queries[q].predictedLevel)];
        EXPECT_LT(std::fabs(kp.pt.x - queries[q].uv.x()), r);
        EXPECT_LT(std::fabs(kp.pt.y - queries[q].uv.y()), r);
        EXPECT_TRUE(used.insert(match[q]).second) << "feature " << match[q] << " matched twice";
        correct += v.correct(q, static_cast<size_t>(match[q]));
    }
    EXPECT_EQ(n, counted);
    std::printf("projection: %d matches of %zu queries, %d correct\n", n, queries.size(), correct);
    EXPECT_GE(n, 400);
    // The misses are neighbouring corners 3-7 px away that won where the
    // true corner was not detected in view 2 (TH_HIGH is lenient).
    EXPECT_GE(correct, n * 90 / 100);
}

TEST(SearchByProjection, SkipsAlreadyMatchedFeatures) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v = test::makeTwoViews(orb, test::similarity(3.0, 1.0, {5, 5}, 0), 42);
    const auto queries = projectionQueries(v, 4.0f);
    std::vector<char> matched(v.kps2.size(), 0);
    for (size_t i = 0; i < matched.size(); i += 3) matched[i] = 1;
    std::vector<int> all, some;
    const int nAll = searchByProjection(queries, v.kps2, v.desc2, v.grid2, {}, all, 0.8f, TH_HIGH,
                                        &orb.scaleFactors());
    const int nSome = searchByProjection(queries, v.kps2, v.desc2, v.grid2, matched, some, 0.8f,
                                         TH_HIGH, &orb.scaleFactors());
    for (int m : some) {
        if (m >= 0) {
            EXPECT_FALSE(matched[static_cast<size_t>(m)]);
        }
    }
    EXPECT_LT(nSome, nAll);
    EXPECT_GT(nSome, nAll / 2);
    // A wrong mask size is a caller bug: nothing is matched.
    std::vector<int> none;
    EXPECT_EQ(
        searchByProjection(queries, v.kps2, v.desc2, v.grid2, std::vector<char>(5, 0), none, 0.8f),
        0);
}

// Two candidates with near-equal descriptors around one query: the ratio
// test rejects the match only when both lie on the same level.
TEST(SearchByProjection, RatioTestOnlyWithinALevel) {
    cv::Mat desc(2, 32, CV_8U, cv::Scalar(0));
    uint8_t query[32] = {};
    desc.at<uint8_t>(0, 0) = 0x1F;  // distance 5
    desc.at<uint8_t>(1, 0) = 0x3F;  // distance 6: 5 > 0.8 * 6
    for (int secondLevel : {0, 1}) {
        std::vector<cv::KeyPoint> kps(2, cv::KeyPoint(cv::Point2f(100, 100), 31));
        kps[0].octave = 0;
        kps[1].octave = secondLevel;
        kps[1].pt.x = 101;
        const FeatureGrid grid(kps, {0, 640, 0, 480});
        std::vector<int> match;
        const int n = searchByProjection({{Eigen::Vector2f(100, 100), 0, 3.0f, query}}, kps, desc,
                                         grid, {}, match, 0.8f);
        if (secondLevel == 0) {
            EXPECT_EQ(n, 0);
            EXPECT_EQ(match[0], -1);
        } else {
            EXPECT_EQ(n, 1);
            EXPECT_EQ(match[0], 0);
        }
    }
}

TEST(SearchByProjectionWithRotation, MatchesAgreeAndRotationCheckRemovesOutliers) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v = test::makeTwoViews(orb, test::similarity(25.0, 1.0, {8, -4}, 0), 43);
    std::vector<TrackedQuery> queries;
    for (size_t i = 0; i < v.kps1.size(); ++i) {
        const cv::Point2f p = test::apply(v.H, v.kps1[i].pt);
        TrackedQuery q;
        q.uv = Eigen::Vector2f(p.x, p.y);
        q.octave = v.kps1[i].octave;
        q.radius = 5.0f;
        // A third of the queries are decoys: an unrelated feature (its
        // descriptor and angle) at the wrong place. Whatever they match is
        // wrong, at a random rotation.
        const size_t src = i % 3 == 0 ? (i * 7919 + 13) % v.kps1.size() : i;
        q.angle = v.kps1[src].angle;
        q.descriptor = v.desc1.ptr<uint8_t>(static_cast<int>(src));
        queries.push_back(q);
    }
    std::vector<int> checked, unchecked;
    const int nChecked = searchByProjectionWithRotation(
        queries, v.kps2, v.desc2, v.grid2, {}, checked, TH_HIGH, true, &orb.scaleFactors());
    const int nUnchecked = searchByProjectionWithRotation(
        queries, v.kps2, v.desc2, v.grid2, {}, unchecked, TH_HIGH, false, &orb.scaleFactors());
    auto score = [&](const std::vector<int>& m, int& correct, int& wrong) {
        correct = wrong = 0;
        for (size_t q = 0; q < m.size(); ++q) {
            if (m[q] < 0) continue;
            const bool ok = q % 3 != 0 && v.correct(q, static_cast<size_t>(m[q]));
            (ok ? correct : wrong) += 1;
        }
    };
    int goodC, badC, goodU, badU;
    score(checked, goodC, badC);
    score(unchecked, goodU, badU);
    EXPECT_EQ(nChecked, goodC + badC);
    EXPECT_EQ(nUnchecked, goodU + badU);
    std::printf("tracking: without rotation check %d right / %d wrong, with %d right / %d wrong\n",
                goodU, badU, goodC, badC);
    EXPECT_GE(goodU, 300);
    EXPECT_GT(badU, 30);        // the decoys did produce wrong matches
    EXPECT_LT(badC, badU / 3);  // most of them turn inconsistently
    // Orientation noise has a tail (about 10 % of the right matches turn by
    // over 12 deg more or less than the image), so bins of 12 deg cost a few.
    EXPECT_GE(goodC, goodU * 88 / 100);
}

}  // namespace
}  // namespace slam
