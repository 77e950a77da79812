#include <set>

#include <gtest/gtest.h>

#include "slam/match/orb_matcher.h"
#include "two_view_fixture.h"

namespace slam {
namespace {

TEST(SearchForInitialization, MatchesAgreeWithTheWarp) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v =
        test::makeTwoViews(orb, test::similarity(4.0, 1.0, {12, -7}, 2e-5), 31);
    std::vector<cv::Point2f> prev;
    for (const cv::KeyPoint& kp : v.kps1) prev.push_back(kp.pt);
    std::vector<int> matches12;
    const int n =
        searchForInitialization(v.kps1, v.desc1, v.kps2, v.desc2, v.grid2, prev, matches12);
    ASSERT_EQ(matches12.size(), v.kps1.size());
    int counted = 0, correct = 0;
    std::set<int> used;
    for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
        const int i2 = matches12[i1];
        if (i2 < 0) {
            EXPECT_EQ(prev[i1], v.kps1[i1].pt) << "unmatched positions stay as they were";
            continue;
        }
        ++counted;
        EXPECT_EQ(v.kps1[i1].octave, 0);
        EXPECT_EQ(v.kps2[static_cast<size_t>(i2)].octave, 0);
        EXPECT_TRUE(used.insert(i2).second) << "frame-2 feature " << i2 << " matched twice";
        EXPECT_EQ(prev[i1], v.kps2[static_cast<size_t>(i2)].pt);
        correct += v.correct(i1, static_cast<size_t>(i2), 2.0f);
    }
    EXPECT_EQ(n, counted);
    std::printf("initialization: %d matches of %d level-0 features, %d correct\n", n,
                orb.featuresPerLevel()[0], correct);
    EXPECT_GE(n, 80);
    EXPECT_GE(correct, n * 93 / 100);
}

TEST(SearchForInitialization, WindowLimitsTheSearch) {
    // A shift larger than the window leaves nothing to find.
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v = test::makeTwoViews(orb, test::similarity(0, 1.0, {60, 0}, 0), 32);
    std::vector<cv::Point2f> prev;
    for (const cv::KeyPoint& kp : v.kps1) prev.push_back(kp.pt);
    std::vector<int> matches12;
    const int wide = searchForInitialization(v.kps1, v.desc1, v.kps2, v.desc2, v.grid2, prev,
                                             matches12, 0.9f, true, 100);
    std::vector<cv::Point2f> prev2;
    for (const cv::KeyPoint& kp : v.kps1) prev2.push_back(kp.pt);
    const int narrow = searchForInitialization(v.kps1, v.desc1, v.kps2, v.desc2, v.grid2, prev2,
                                               matches12, 0.9f, true, 40);
    EXPECT_GE(wide, 100);
    EXPECT_LE(narrow, wide / 10);
    // With the motion as prediction, the small window suffices again.
    for (auto& p : prev2) p += cv::Point2f(60, 0);
    const int predicted = searchForInitialization(v.kps1, v.desc1, v.kps2, v.desc2, v.grid2, prev2,
                                                  matches12, 0.9f, true, 40);
    EXPECT_GE(predicted, wide * 9 / 10);
}

TEST(SearchForInitialization, RejectsInconsistentInput) {
    const OrbExtractor orb(OrbParams{});
    const test::TwoViews v = test::makeTwoViews(orb, test::similarity(0, 1.0, {3, 0}, 0), 33);
    std::vector<cv::Point2f> prev(3);  // wrong size
    std::vector<int> matches12;
    EXPECT_EQ(searchForInitialization(v.kps1, v.desc1, v.kps2, v.desc2, v.grid2, prev, matches12),
              0);
    EXPECT_EQ(matches12.size(), v.kps1.size());
    for (int m : matches12) EXPECT_EQ(m, -1);
    std::vector<cv::Point2f> ok;
    for (const cv::KeyPoint& kp : v.kps1) ok.push_back(kp.pt);
    EXPECT_EQ(searchForInitialization(v.kps1, v.desc1.rowRange(0, 10), v.kps2, v.desc2, v.grid2, ok,
                                      matches12),
              0);
}

}  // namespace
}  // namespace slam
