#include "slam/vocab/vocabulary_trainer.h"

#include <cmath>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "slam/vocab/seeded_random.h"
#include "slam/vocab/vocabulary_file.h"
#include "vocab_test_support.h"

namespace slam {
namespace {

using Bytes = std::array<std::uint8_t, 32>;

Bytes randomDescriptor(SeededRandom& rng) {
    Bytes d;
    for (auto& b : d) b = static_cast<std::uint8_t>(rng.next());
    return d;
}

Bytes flipBits(Bytes d, int count, SeededRandom& rng) {
    for (int i = 0; i < count; ++i) {
        const auto bit = rng.below(256);
        d[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    }
    return d;
}

cv::Mat toMat(const std::vector<Bytes>& ds) {
    cv::Mat m(static_cast<int>(ds.size()), 32, CV_8U);
    for (std::size_t i = 0; i < ds.size(); ++i)
        std::memcpy(m.ptr(static_cast<int>(i)), ds[i].data(), 32);
    return m;
}

// Six random centres (pairwise ~128 bits apart) and noisy copies within 12
// bits: the true clustering is known exactly.
struct ClusteredSet {
    std::vector<Bytes> centres;
    std::vector<cv::Mat> images;          // what training sees
    std::vector<std::vector<int>> truth;  // centre of each row of each image
};

ClusteredSet clusteredSet(int images) {
    SeededRandom rng(42);
    ClusteredSet set;
    for (int c = 0; c < 6; ++c) set.centres.push_back(randomDescriptor(rng));
    for (int i = 0; i < images; ++i) {
        std::vector<Bytes> rows;
        std::vector<int> truth;
        // Centre 0 appears in every image, centre 5 only in image 0.
        for (int c = 0; c < 6; ++c) {
            if (c == 5 && i != 0) continue;
            if (c > 0 && c < 5 && (i + c) % 2 == 0) continue;
            for (int r = 0; r < 8; ++r) {
                rows.push_back(
                    flipBits(set.centres[static_cast<std::size_t>(c)], rng.range(0, 12), rng));
                truth.push_back(c);
            }
        }
        set.images.push_back(toMat(rows));
        set.truth.push_back(truth);
    }
    return set;
}

TEST(VocabularyTrainer, RecoversKnownClustersAndIdf) {
    const ClusteredSet set = clusteredSet(10);
    VocabularyParams p;
    p.branching = 6;
    p.depth = 1;
    auto voc = VocabularyTrainer(p).train(set.images);
    ASSERT_TRUE(voc.ok()) << voc.error().message;
    ASSERT_EQ(voc->wordCount(), 6u);
    EXPECT_EQ(voc->trainingImages(), 10u);

    std::vector<std::set<WordId>> wordsOfCentre(6);
    for (std::size_t i = 0; i < set.images.size(); ++i)
        for (int r = 0; r < set.images[i].rows; ++r)
            wordsOfCentre[static_cast<std::size_t>(set.truth[i][static_cast<std::size_t>(r)])]
                .insert(voc->wordOf(set.images[i].ptr(r)));
    std::set<WordId> all;
    for (const auto& words : wordsOfCentre) {
        EXPECT_EQ(words.size(), 1u);  // one word per true cluster ...
        all.insert(words.begin(), words.end());
    }
    EXPECT_EQ(all.size(), 6u);  // ... and a different one for each

    const WordId everywhere = *wordsOfCentre[0].begin();
    const WordId once = *wordsOfCentre[5].begin();
    EXPECT_DOUBLE_EQ(voc->wordWeight(everywhere), 0.0);  // log(10 / 10)
    EXPECT_DOUBLE_EQ(voc->wordWeight(once), std::log(10.0));
    EXPECT_DOUBLE_EQ(voc->wordWeight(*wordsOfCentre[1].begin()), std::log(2.0));  // in 5 of 10
}

TEST(VocabularyTrainer, RespectsBranchingAndDepth) {
    std::vector<cv::Mat> descriptors;
    for (std::uint64_t s = 0; s < 8; ++s)
        descriptors.push_back(
            testing::orbFeatures(testing::syntheticImage(700 + s), 500).descriptors);
    VocabularyParams p;
    p.branching = 5;
    p.depth = 3;
    auto voc = VocabularyTrainer(p).train(descriptors);
    ASSERT_TRUE(voc.ok()) << voc.error().message;
    EXPECT_LE(voc->nodeCount(), 1u + 5u + 25u + 125u);
    EXPECT_GT(voc->wordCount(), 100u);  // 4000 descriptors fill most of the 125 leaves
    for (NodeId n = 0; n < voc->nodeCount(); ++n) EXPECT_LE(voc->levelOf(n), 3);
    std::vector<int> children(voc->nodeCount(), 0);
    for (NodeId n = 1; n < voc->nodeCount(); ++n) ++children[voc->data().parents[n]];
    for (int c : children) EXPECT_LE(c, 5);
}

TEST(VocabularyTrainer, IsDeterministicForASeed) {
    std::vector<cv::Mat> descriptors;
    for (std::uint64_t s = 0; s < 10; ++s)
        descriptors.push_back(
            testing::orbFeatures(testing::syntheticImage(800 + s), 500).descriptors);
    VocabularyParams p;
    p.branching = 8;
    p.depth = 3;
    p.seed = 3;
    auto a = VocabularyTrainer(p).train(descriptors);
    auto b = VocabularyTrainer(p).train(descriptors);
    ASSERT_TRUE(a.ok() && b.ok());
    const std::string pa = testing::scratchPath("a.kvoc"), pb = testing::scratchPath("b.kvoc");
    ASSERT_TRUE(a->save(pa).ok());
    ASSERT_TRUE(b->save(pb).ok());
    auto ra = VocabularyFile::read(pa), rb = VocabularyFile::read(pb);
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ(VocabularyFile::serialise(*ra), VocabularyFile::serialise(*rb));
    EXPECT_EQ(a->id(), b->id());

    p.seed = 4;
    auto c = VocabularyTrainer(p).train(descriptors);
    ASSERT_TRUE(c.ok());
    EXPECT_NE(c->id(), a->id());
}

TEST(VocabularyTrainer, ReportsBadInput) {
    VocabularyParams p;
    p.branching = 1;
    auto v = VocabularyTrainer(p).train({cv::Mat(4, 32, CV_8U, cv::Scalar(1))});
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().message.find("branching"), std::string::npos);

    p = VocabularyParams{};
    v = VocabularyTrainer(p).train({cv::Mat(4, 32, CV_8U, cv::Scalar(1)), cv::Mat(4, 32, CV_32F)});
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().message.find("image 1"), std::string::npos) << v.error().message;

    v = VocabularyTrainer(p).train({cv::Mat(), cv::Mat()});
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().message.find("no descriptors"), std::string::npos);
}

TEST(VocabularyTrainer, IdenticalDescriptorsMakeOneWord) {
    VocabularyParams p;
    p.branching = 4;
    p.depth = 3;
    auto v = VocabularyTrainer(p).train({cv::Mat(50, 32, CV_8U, cv::Scalar(0x5a))});
    ASSERT_TRUE(v.ok()) << v.error().message;
    EXPECT_EQ(v->nodeCount(), 1u);
    EXPECT_EQ(v->wordCount(), 1u);
}

}  // namespace
}  // namespace slam
