#include "slam/vocab/bow_vector.h"

#include <gtest/gtest.h>

#include "slam/vocab/feature_vector.h"

namespace slam {
namespace {

TEST(BowVector, SumsSortsAndNormalises) {
    const BowVector v =
        BowVector::fromContributions({{7, 1.0}, {2, 0.5}, {7, 1.0}, {3, 0.0}, {2, 0.5}, {9, -1.0}});
    ASSERT_EQ(v.size(), 2u);  // zero and negative weights dropped
    EXPECT_EQ(v.entries()[0].word, 2u);
    EXPECT_EQ(v.entries()[1].word, 7u);
    EXPECT_DOUBLE_EQ(v.entries()[0].weight, 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(v.entries()[1].weight, 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(v.weight(7), 2.0 / 3.0);
    EXPECT_EQ(v.weight(3), 0.0);
    EXPECT_TRUE(BowVector::fromContributions({}).empty());
}

TEST(BowVector, L1ScoreMatchesTheDefinition) {
    const BowVector a = BowVector::fromContributions({{1, 0.5}, {2, 0.25}, {3, 0.25}});
    const BowVector b = BowVector::fromContributions({{2, 0.5}, {3, 0.25}, {4, 0.25}});
    // |a - b|_1 = 0.5 + 0.25 + 0 + 0.25 = 1.0 -> 1 - 0.5 = 0.5
    EXPECT_DOUBLE_EQ(l1Score(a, b), 0.5);
    EXPECT_DOUBLE_EQ(l1Score(b, a), 0.5);
    EXPECT_DOUBLE_EQ(l1Score(a, a), 1.0);
    const BowVector c = BowVector::fromContributions({{10, 1.0}});
    EXPECT_DOUBLE_EQ(l1Score(a, c), 0.0);
    EXPECT_DOUBLE_EQ(l1Score(a, BowVector()), 0.0);
}

TEST(FeatureVector, GroupsByNodeWithSortedIndices) {
    const FeatureVector fv = FeatureVector::fromPairs({{5, 3}, {2, 1}, {5, 0}, {2, 4}, {9, 2}});
    ASSERT_EQ(fv.size(), 3u);
    EXPECT_EQ(fv.nodes()[0], (FeatureNode{2, {1, 4}}));
    EXPECT_EQ(fv.nodes()[1], (FeatureNode{5, {0, 3}}));
    EXPECT_EQ(fv.nodes()[2], (FeatureNode{9, {2}}));
    EXPECT_EQ(fv.featureCount(), 5u);
}

}  // namespace
}  // namespace slam
