#include "slam/match/rotation_histogram.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace slam {
namespace {

TEST(RotationHistogram, BinsCoverTheCircle) {
    RotationHistogram h;
    EXPECT_EQ(h.bins(), 30);
    EXPECT_EQ(h.binOf(0.0f), 0);
    EXPECT_EQ(h.binOf(11.9f), 0);
    EXPECT_EQ(h.binOf(12.0f), 1);
    EXPECT_EQ(h.binOf(359.99f), 29);
    EXPECT_EQ(h.binOf(360.0f), 0);
    EXPECT_EQ(h.binOf(-1.0f), 29);   // wrapped to 359
    EXPECT_EQ(h.binOf(-350.0f), 0);  // 10
    EXPECT_EQ(h.binOf(725.0f), 0);   // 5
}

TEST(RotationHistogram, KeepsTheThreeMostVotedBins) {
    RotationHistogram h;
    int id = 0;
    std::vector<int> expected;
    auto vote = [&](float angle, int n, bool kept) {
        for (int i = 0; i < n; ++i) {
            if (kept) expected.push_back(id);
            h.add(angle, id++);
        }
    };
    vote(5, 50, true);
    vote(100, 30, true);
    vote(-150, 20, true);  // 210 deg
    vote(300, 10, false);  // fourth bin
    vote(40, 3, false);
    EXPECT_EQ(h.keepTopThree(), expected);
    EXPECT_EQ(h.rejected().size(), 13u);
}

TEST(RotationHistogram, DropsBinsUnderATenthOfTheFirst) {
    // Second bin weak: the third goes with it even if it is not weaker.
    RotationHistogram h;
    for (int i = 0; i < 100; ++i) h.add(20, i);
    for (int i = 100; i < 109; ++i) h.add(90, i);
    for (int i = 109; i < 118; ++i) h.add(190, i);
    const std::vector<int> kept = h.keepTopThree();
    ASSERT_EQ(kept.size(), 100u);
    EXPECT_EQ(kept.back(), 99);
    // Exactly a tenth is enough.
    RotationHistogram g;
    for (int i = 0; i < 100; ++i) g.add(20, i);
    for (int i = 100; i < 110; ++i) g.add(90, i);
    EXPECT_EQ(g.keepTopThree().size(), 110u);
}

TEST(RotationHistogram, KeepsTheNeighboursOfTheMainBin) {
    // One rotation near a bin edge (336 deg) split 100 : 4, plus 4 votes two
    // bins away: the straddling side stays, the far one goes.
    RotationHistogram h;
    for (int i = 0; i < 100; ++i) h.add(-25.0f, i);    // 335: bin 27
    for (int i = 100; i < 104; ++i) h.add(-23.5f, i);  // 336.5: bin 28
    for (int i = 104; i < 108; ++i) h.add(-1.0f, i);   // 359: bin 29
    const std::vector<int> kept = h.keepTopThree();
    EXPECT_EQ(kept.size(), 104u);
    EXPECT_EQ(kept.back(), 103);
    // Wrapping: the main bin 0 keeps bin 29.
    RotationHistogram w;
    for (int i = 0; i < 50; ++i) w.add(3.0f, i);
    w.add(358.0f, 50);
    EXPECT_EQ(w.keepTopThree().size(), 51u);
}

TEST(RotationHistogram, TiesGoToTheLowerBin) {
    RotationHistogram h;
    // Four bins with two votes each: the upper one loses.
    for (int b = 0; b < 4; ++b)
        for (int k = 0; k < 2; ++k) h.add(static_cast<float>(b * 90 + 1), b * 2 + k);
    EXPECT_EQ(h.keepTopThree(), (std::vector<int>{0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(RotationHistogram().keepTopThree().empty());
}

TEST(RotationHistogram, ConvenienceFunctionIndexesTheInput) {
    std::vector<float> diffs(40, 33.0f);
    diffs[7] = 200.0f;
    diffs[9] = 250.0f;
    diffs[11] = 300.0f;
    diffs[13] = 100.0f;  // single votes: under a tenth of the main bin
    const std::vector<int> kept = rotationConsistentIndices(diffs);
    EXPECT_EQ(kept.size(), 36u);
    for (int outlier : {7, 9, 11, 13}) EXPECT_EQ(std::count(kept.begin(), kept.end(), outlier), 0);
}

}  // namespace
}  // namespace slam
