#include "slam/vocab/vocabulary.h"

#include <cstring>

#include <gtest/gtest.h>

namespace slam {
namespace {

// Descriptor with bits [from, to) set.
std::vector<std::uint8_t> bits(int from, int to) {
    std::vector<std::uint8_t> d(32, 0);
    for (int b = from; b < to; ++b)
        d[static_cast<std::size_t>(b / 8)] |= static_cast<std::uint8_t>(1u << (b % 8));
    return d;
}

void addNode(VocabularyData& v, std::uint32_t parent, const std::vector<std::uint8_t>& d,
             double w) {
    v.parents.push_back(parent);
    v.descriptors.insert(v.descriptors.end(), d.begin(), d.end());
    v.weights.push_back(w);
}

// root -> {1: zeros, 2: ones}; 1 -> {3: zeros, 4: bits 0..63}; 2 -> {5: ones, 6: bits 64..255}
VocabularyData twoLevelTree() {
    VocabularyData v;
    v.branching = 2;
    v.depth = 2;
    v.trainingImages = 10;
    addNode(v, VocabularyData::kNoParent, bits(0, 0), 0.0);
    addNode(v, 0, bits(0, 0), 0.0);
    addNode(v, 0, bits(0, 256), 0.0);
    addNode(v, 1, bits(0, 0), 1.0);
    addNode(v, 1, bits(0, 64), 2.0);
    addNode(v, 2, bits(0, 256), 3.0);
    addNode(v, 2, bits(64, 256), 0.0);
    return v;
}

cv::Mat rows(const std::vector<std::vector<std::uint8_t>>& ds) {
    cv::Mat m(static_cast<int>(ds.size()), 32, CV_8U);
    for (std::size_t i = 0; i < ds.size(); ++i)
        std::memcpy(m.ptr(static_cast<int>(i)), ds[i].data(), 32);
    return m;
}

TEST(Vocabulary, TransformDescendsByHammingDistance) {
    auto voc = Vocabulary::create(twoLevelTree(), "test tree");
    ASSERT_TRUE(voc.ok()) << voc.error().message;
    EXPECT_EQ(voc->wordCount(), 4u);
    EXPECT_EQ(voc->nodeOfWord(0), 3u);
    EXPECT_EQ(voc->nodeOfWord(3), 6u);

    const cv::Mat d = rows({bits(0, 0), bits(0, 60), bits(0, 256), bits(64, 256), bits(0, 0)});
    EXPECT_EQ(voc->wordOf(d.ptr(0)), 0u);
    EXPECT_EQ(voc->wordOf(d.ptr(1)), 1u);
    EXPECT_EQ(voc->wordOf(d.ptr(2)), 2u);
    EXPECT_EQ(voc->wordOf(d.ptr(3)), 3u);

    // TF-IDF: word 0 twice (idf 1), word 1 once (idf 2), word 2 once (idf 3),
    // word 3 has idf 0 and is dropped; L1-normalised over 7.
    const BowVector bow = voc->transform(d);
    ASSERT_EQ(bow.size(), 3u);
    EXPECT_DOUBLE_EQ(bow.weight(0), 2.0 / 7.0);
    EXPECT_DOUBLE_EQ(bow.weight(1), 2.0 / 7.0);
    EXPECT_DOUBLE_EQ(bow.weight(2), 3.0 / 7.0);
    EXPECT_DOUBLE_EQ(voc->score(bow, bow), 1.0);

    BowVector bow2;
    FeatureVector byParent, byWord, byRoot;
    voc->transform(d, 1, bow2, byParent);
    EXPECT_EQ(bow2, bow);
    ASSERT_EQ(byParent.size(), 2u);
    EXPECT_EQ(byParent.nodes()[0], (FeatureNode{1, {0, 1, 4}}));
    EXPECT_EQ(byParent.nodes()[1], (FeatureNode{2, {2, 3}}));
    voc->transform(d, 0, bow2, byWord);
    ASSERT_EQ(byWord.size(), 4u);
    EXPECT_EQ(byWord.nodes()[0], (FeatureNode{3, {0, 4}}));
    EXPECT_EQ(byWord.nodes()[3], (FeatureNode{6, {3}}));
    voc->transform(d, 7, bow2, byRoot);
    ASSERT_EQ(byRoot.size(), 1u);
    EXPECT_EQ(byRoot.nodes()[0].node, 0u);
    EXPECT_EQ(byRoot.featureCount(), 5u);

    EXPECT_TRUE(voc->transform(cv::Mat()).empty());
    EXPECT_THROW((void)voc->transform(cv::Mat(3, 16, CV_8U, cv::Scalar(0))), std::invalid_argument);
    EXPECT_THROW((void)voc->transform(cv::Mat(3, 32, CV_32F, cv::Scalar(0))),
                 std::invalid_argument);
}

TEST(Vocabulary, ShallowWordStandsForItsLevel) {
    // root -> {1: leaf zeros, 2: ones}; 2 -> {3, 4}
    VocabularyData v;
    v.branching = 2;
    v.depth = 2;
    addNode(v, VocabularyData::kNoParent, bits(0, 0), 0.0);
    addNode(v, 0, bits(0, 0), 1.0);
    addNode(v, 0, bits(0, 256), 0.0);
    addNode(v, 2, bits(0, 256), 1.0);
    addNode(v, 2, bits(0, 128), 1.0);
    auto voc = Vocabulary::create(v, "unbalanced");
    ASSERT_TRUE(voc.ok()) << voc.error().message;
    BowVector bow;
    FeatureVector fv;
    voc->transform(rows({bits(0, 0), bits(0, 250)}), 0, bow, fv);
    ASSERT_EQ(fv.size(), 2u);
    EXPECT_EQ(fv.nodes()[0].node, 1u);  // the level-1 word itself
    EXPECT_EQ(fv.nodes()[1].node, 3u);
}

TEST(Vocabulary, RejectsMalformedTrees) {
    auto expectError = [](VocabularyData v, const std::string& what) {
        auto voc = Vocabulary::create(std::move(v), "bad.kvoc");
        ASSERT_FALSE(voc.ok()) << "accepted a tree with " << what;
        EXPECT_NE(voc.error().message.find("bad.kvoc"), std::string::npos) << voc.error().message;
        EXPECT_NE(voc.error().message.find(what), std::string::npos) << voc.error().message;
    };
    VocabularyData v = twoLevelTree();
    v.parents[0] = 3;
    expectError(v, "root");
    v = twoLevelTree();
    std::swap(v.parents[4], v.parents[5]);  // children of node 1 no longer contiguous
    expectError(v, "contiguous");
    v = twoLevelTree();
    v.parents[6] = 7;
    expectError(v, "lower node id");
    v = twoLevelTree();
    v.branching = 1;
    expectError(v, "branching");
    v = twoLevelTree();
    v.parents[2] = 1;  // node 1 gets children 2, 3, 4
    expectError(v, "more than k = 2 children");
    v = twoLevelTree();
    v.depth = 1;
    expectError(v, "deeper than L = 1");
    v = twoLevelTree();
    v.weights[3] = -1.0;
    expectError(v, "weight");
    v = twoLevelTree();
    v.weights.pop_back();
    expectError(v, "node count");
}

// Found by tests/fuzz/fuzz_vocabulary (corpus: found-weight-overflowing-its-sum):
// finite weights near DBL_MAX overflowed a BoW vector's L1 sum to infinity,
// and a word counted twice normalised to inf / inf, a NaN similarity that
// place recognition's comparisons would have passed over silently.
TEST(Vocabulary, WeightsBeyondAnyIdfAreRefusedSoThatBowSumsStayFinite) {
    VocabularyData v = twoLevelTree();
    v.weights[5] = 1e300;
    auto voc = Vocabulary::create(v, "huge.kvoc");
    ASSERT_FALSE(voc.ok()) << "accepted a weight of 1e300";
    EXPECT_EQ(voc.error().message, "huge.kvoc: node 5 has weight 1e+300, expected a finite value in [0, 1e+06]");
    v.weights[5] = 1e6;  // the bound itself: a sum over 2^31 features stays finite
    auto ok = Vocabulary::create(v, "bound.kvoc");
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    const cv::Mat d = rows({bits(0, 256), bits(0, 256), bits(0, 0)});
    const double s = ok->score(ok->transform(d), ok->transform(rows({bits(0, 256)})));
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
}

}  // namespace
}  // namespace slam
