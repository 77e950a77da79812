// The shipped vocabulary and the keyframe database on real sequences: with
// every 5th frame as a keyframe, a frame in between must find a keyframe
// within a few frames of it as its best relocalisation candidate. The
// vocabulary was trained on procedural images only, so this measures how it
// generalises to real imagery.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "slam/vocab/keyframe_database.h"
#include "slam/vocab/vocabulary.h"
#include "training_set.h"
#include "vocab_test_support.h"

namespace slam {
namespace {

std::string dataRoot() {
    const char* env = std::getenv("KPNSLAM_DATA");
    return env ? env : std::string(KPNSLAM_SOURCE_DIR) + "/../shared/data";
}

struct Recall {
    int queries = 0;
    int hits = 0;
};

Recall placeRecall(const Vocabulary& vocabulary, const std::string& sequence, int tolerance) {
    auto folder = tools::aslImageFolder(sequence);
    EXPECT_TRUE(folder.ok());
    auto images = tools::listImages(*folder);
    EXPECT_TRUE(images.ok());
    std::vector<BowVector> bows;
    for (const std::string& path : *images) {
        const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
        EXPECT_FALSE(gray.empty()) << path;
        bows.push_back(vocabulary.transform(testing::orbFeatures(gray).descriptors));
    }
    KeyframeDatabase db(vocabulary);
    constexpr int kStep = 5;
    for (int i = 0; i < static_cast<int>(bows.size()); i += kStep)
        EXPECT_TRUE(db.add(i, bows[static_cast<std::size_t>(i)]).ok());
    Recall r;
    for (int q = 2; q < static_cast<int>(bows.size()); q += kStep) {
        const auto candidates =
            db.relocalisationCandidates(bows[static_cast<std::size_t>(q)], {}, {});
        ++r.queries;
        if (!candidates.empty() && std::abs(candidates.front().id - q) <= tolerance) ++r.hits;
    }
    return r;
}

class PlaceRecognitionDataset : public ::testing::Test {
protected:
    void SetUp() override {
        auto v = Vocabulary::load(testing::shippedVocabularyPath());
        ASSERT_TRUE(v.ok()) << v.error().message;
        vocabulary_.emplace(std::move(v).value());
    }
    void check(const std::string& name, int tolerance, double minRecall) {
        const std::string sequence = dataRoot() + "/" + name;
        if (!std::filesystem::exists(sequence))
            GTEST_SKIP() << sequence << " not found (set KPNSLAM_DATA to the shared data folder)";
        const Recall r = placeRecall(*vocabulary_, sequence, tolerance);
        const double recall = r.queries ? static_cast<double>(r.hits) / r.queries : 0.0;
        std::printf("%s: recall@1 %.3f (%d of %d queries within %d frames)\n", name.c_str(), recall,
                    r.hits, r.queries, tolerance);
        EXPECT_GE(recall, minRecall);
    }
    std::optional<Vocabulary> vocabulary_;
};

TEST_F(PlaceRecognitionDataset, Kitti00) {
    check("kitti00_first200", 3, 0.9);
}

TEST_F(PlaceRecognitionDataset, EurocMh05) {
    check("euroc_MH_05_difficult_seg", 3, 0.9);
}

}  // namespace
}  // namespace slam
