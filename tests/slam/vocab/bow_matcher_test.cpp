#include "slam/vocab/bow_matcher.h"

#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "slam/vocab/vocabulary.h"
#include "vocab_test_support.h"

namespace slam {
namespace {

// Descriptor whose first `n` bits are set, offset by `tag` in byte 31 so
// distinct rows stay distinct.
void setRow(cv::Mat& m, int row, int n) {
    std::memset(m.ptr(row), 0, 32);
    for (int b = 0; b < n; ++b) m.ptr(row)[b / 8] |= static_cast<std::uint8_t>(1u << (b % 8));
}

TEST(BowMatcher, AppliesThresholdRatioAndUniqueness) {
    cv::Mat d1(4, 32, CV_8U), d2(5, 32, CV_8U);
    setRow(d1, 0, 0);    // node 10: clear best (d2 row 0, 0 bits) over 40 bits
    setRow(d1, 1, 100);  // node 10: nearest is d2 row 2 at 60 > maxDistance 50
    setRow(d1, 2, 20);   // node 20: 20 vs 24 bits: fails the ratio test
    setRow(d1, 3, 1);    // node 10: best is d2 row 0 (1 bit) but row 0 goes to d1 row 0
    setRow(d2, 0, 0);
    setRow(d2, 1, 40);
    setRow(d2, 2, 160);
    setRow(d2, 3, 0);   // node 20
    setRow(d2, 4, 44);  // node 20
    const FeatureVector f1 = FeatureVector::fromPairs({{10, 0}, {10, 1}, {20, 2}, {10, 3}});
    const FeatureVector f2 =
        FeatureVector::fromPairs({{10, 0}, {10, 1}, {10, 2}, {20, 3}, {20, 4}});
    const BowMatcher matcher;
    const auto m = matcher.match(f1, d1, f2, d2);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0], (DescriptorMatch{0, 0, 0}));

    // Without row 0 of the first image, row 3 claims d2 row 0 (1 vs 39 bits).
    const auto masked = matcher.match(f1, d1, f2, d2, {0, 1, 1, 1});
    ASSERT_EQ(masked.size(), 1u);
    EXPECT_EQ(masked[0], (DescriptorMatch{3, 0, 1}));
    // Masking d2 row 0 leaves d1 rows 0 and 3 with d2 row 1 as best (40 and
    // 39 bits) and no second best besides row 2: row 3 wins it.
    const auto masked2 = matcher.match(f1, d1, f2, d2, {}, {0, 1, 1, 1, 1});
    ASSERT_EQ(masked2.size(), 1u);
    EXPECT_EQ(masked2[0], (DescriptorMatch{3, 1, 39}));

    // Features never meet across nodes.
    const FeatureVector other =
        FeatureVector::fromPairs({{11, 0}, {11, 1}, {11, 2}, {21, 3}, {21, 4}});
    EXPECT_TRUE(matcher.match(f1, d1, other, d2).empty());

    EXPECT_THROW((void)matcher.match(FeatureVector::fromPairs({{10, 7}}), d1, f2, d2),
                 std::invalid_argument);
    EXPECT_THROW((void)matcher.match(f1, d1, f2, d2, {1, 1}), std::invalid_argument);
}

TEST(BowMatcher, RotationCheckDropsMatchesOutsideTheDominantRotation) {
    // 21 exact pairs, each alone in its node; 20 rotate by 10 degrees, one by 180.
    constexpr int kPairs = 21;
    cv::Mat d(kPairs, 32, CV_8U);
    std::vector<std::pair<NodeId, int>> pairs;
    std::vector<float> angles1, angles2;
    for (int i = 0; i < kPairs; ++i) {
        setRow(d, i, i + 1);
        pairs.emplace_back(static_cast<NodeId>(i), i);
        angles1.push_back(static_cast<float>(15 * i));
        angles2.push_back(static_cast<float>(15 * i + (i == 7 ? 180 : 10)));
    }
    const FeatureVector f = FeatureVector::fromPairs(pairs);
    const BowMatcher matcher;
    EXPECT_EQ(matcher.match(f, d, f, d).size(), 21u);  // no angles: no check
    const auto m = matcher.match(f, d, f, d, {}, {}, angles1, angles2);
    ASSERT_EQ(m.size(), 20u);
    for (const DescriptorMatch& x : m) EXPECT_NE(x.index1, 7);
    EXPECT_THROW((void)matcher.match(f, d, f, d, {}, {}, {1.0f}, angles2), std::invalid_argument);
}

TEST(BowMatcher, MatchesAWarpedImagePairCorrectly) {
    auto voc = Vocabulary::load(testing::shippedVocabularyPath());
    ASSERT_TRUE(voc.ok()) << voc.error().message;
    const cv::Mat img = testing::syntheticImage(920001);
    const cv::Mat h = testing::mildHomography(img.cols, img.rows);
    const testing::OrbFeatures a = testing::orbFeatures(img);
    const testing::OrbFeatures b = testing::orbFeatures(testing::warp(img, h));

    // Grouped at level 2 (100 nodes), as ORB-SLAM2 does.
    BowVector bowA, bowB;
    FeatureVector fa, fb;
    voc->transform(a.descriptors, voc->depth() - 2, bowA, fa);
    voc->transform(b.descriptors, voc->depth() - 2, bowB, fb);
    std::vector<float> anglesA, anglesB;
    for (const cv::KeyPoint& k : a.keypoints) anglesA.push_back(k.angle);
    for (const cv::KeyPoint& k : b.keypoints) anglesB.push_back(k.angle);
    const auto matches =
        BowMatcher().match(fa, a.descriptors, fb, b.descriptors, {}, {}, anglesA, anglesB);

    int correct = 0;
    for (const DescriptorMatch& m : matches) {
        const cv::Point2f p = a.keypoints[static_cast<std::size_t>(m.index1)].pt;
        const cv::Mat x = h * (cv::Mat_<double>(3, 1) << p.x, p.y, 1.0);
        const cv::Point2d expected(x.at<double>(0) / x.at<double>(2),
                                   x.at<double>(1) / x.at<double>(2));
        const cv::Point2f got = b.keypoints[static_cast<std::size_t>(m.index2)].pt;
        // Keypoints of coarse pyramid levels are only located to a few pixels.
        const double tolerance =
            3.0 * static_cast<double>(a.keypoints[static_cast<std::size_t>(m.index1)].size) / 31.0;
        if (cv::norm(cv::Point2d(got) - expected) <= tolerance) ++correct;
    }
    const double fraction = matches.empty() ? 0.0 : static_cast<double>(correct) / matches.size();
    std::printf("BoW-guided matching: %zu matches of %d/%d features, %d correct (%.1f %%)\n",
                matches.size(), a.descriptors.rows, b.descriptors.rows, correct, 100.0 * fraction);
    EXPECT_GE(matches.size(), 150u);
    EXPECT_GE(fraction, 0.9);
}

}  // namespace
}  // namespace slam
