// Tests against the vocabulary shipped in config/vocab/: it loads fast,
// transforms a frame fast, and tells an image and its warped copy from
// unrelated images.
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "slam/vocab/vocabulary.h"
#include "vocab_test_support.h"

namespace slam {
namespace {

class ShippedVocabulary : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const auto t0 = std::chrono::steady_clock::now();
        auto v = Vocabulary::load(testing::shippedVocabularyPath());
        loadMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                      .count();
        ASSERT_TRUE(v.ok()) << v.error().message;
        vocabulary_ = new Vocabulary(std::move(v).value());
    }
    static void TearDownTestSuite() { delete vocabulary_; }
    void SetUp() override { ASSERT_NE(vocabulary_, nullptr); }

    static Vocabulary* vocabulary_;
    static double loadMs_;
};

Vocabulary* ShippedVocabulary::vocabulary_ = nullptr;
double ShippedVocabulary::loadMs_ = 0.0;

// Speed is reported here, not asserted (machines are shared and emulated
// runs are 10x slower); `slam-vocab info` and slam-bench measure it.
TEST_F(ShippedVocabulary, LoadsAndReportsItsLoadTime) {
    std::printf("shipped vocabulary %s: %zu words, %zu nodes, k=%d L=%d, loaded in %.1f ms\n",
                vocabulary_->idString().c_str(), vocabulary_->wordCount(), vocabulary_->nodeCount(),
                vocabulary_->branching(), vocabulary_->depth(), loadMs_);
    EXPECT_EQ(vocabulary_->branching(), 10);
}

TEST_F(ShippedVocabulary, TransformsAFrame) {
    const testing::OrbFeatures f = testing::orbFeatures(testing::syntheticImage(900001), 1000);
    ASSERT_GE(f.descriptors.rows, 900);
    BowVector bow;
    FeatureVector fv;
    vocabulary_->transform(f.descriptors, 2, bow, fv);  // warm-up
    constexpr int kRuns = 50;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kRuns; ++i) vocabulary_->transform(f.descriptors, 2, bow, fv);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        kRuns;
    std::printf("transform of %d descriptors (BoW + feature vector): %.3f ms, %zu words\n",
                f.descriptors.rows, ms, bow.size());
    EXPECT_EQ(fv.featureCount(), static_cast<std::size_t>(f.descriptors.rows));
    EXPECT_GT(bow.size(), 100u);
}

TEST_F(ShippedVocabulary, ImageScoresHighestAgainstItselfAndItsWarpedCopy) {
    // Seeds far from the training seeds, so these images were never seen.
    constexpr int kImages = 12;
    std::vector<BowVector> originals, warped;
    for (int i = 0; i < kImages; ++i) {
        const cv::Mat img = testing::syntheticImage(910000 + static_cast<std::uint64_t>(i));
        const cv::Mat h = testing::mildHomography(img.cols, img.rows);
        originals.push_back(vocabulary_->transform(testing::orbFeatures(img).descriptors));
        warped.push_back(
            vocabulary_->transform(testing::orbFeatures(testing::warp(img, h)).descriptors));
    }
    double worstMargin = 1.0, sumOwn = 0.0, sumOther = 0.0;
    for (int i = 0; i < kImages; ++i) {
        EXPECT_NEAR(vocabulary_->score(originals[static_cast<std::size_t>(i)],
                                       originals[static_cast<std::size_t>(i)]),
                    1.0, 1e-12);
        const double own = vocabulary_->score(originals[static_cast<std::size_t>(i)],
                                              warped[static_cast<std::size_t>(i)]);
        double bestOther = 0.0;
        for (int j = 0; j < kImages; ++j) {
            if (j == i) continue;
            bestOther = std::max({bestOther,
                                  vocabulary_->score(originals[static_cast<std::size_t>(i)],
                                                     originals[static_cast<std::size_t>(j)]),
                                  vocabulary_->score(originals[static_cast<std::size_t>(i)],
                                                     warped[static_cast<std::size_t>(j)])});
        }
        EXPECT_GT(own, bestOther) << "image " << i;
        worstMargin = std::min(worstMargin, own - bestOther);
        sumOwn += own;
        sumOther += bestOther;
    }
    std::printf("score vs warped copy: mean %.3f; best unrelated: mean %.3f; worst margin %.3f\n",
                sumOwn / kImages, sumOther / kImages, worstMargin);
}

}  // namespace
}  // namespace slam
