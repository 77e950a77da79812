#include "slam/vocab/vocabulary_file.h"

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "slam/vocab/vocabulary.h"
#include "slam/vocab/vocabulary_trainer.h"
#include "vocab_test_support.h"

namespace slam {
namespace {

std::vector<std::uint8_t> readBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

class VocabularyFileTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        std::vector<cv::Mat> descriptors;
        for (std::uint64_t s = 0; s < 12; ++s)
            descriptors.push_back(
                testing::orbFeatures(testing::syntheticImage(500 + s), 400).descriptors);
        images_ = new std::vector<cv::Mat>(descriptors);
        VocabularyParams p;
        p.branching = 6;
        p.depth = 3;
        p.description = "file test";
        auto v = VocabularyTrainer(p).train(descriptors);
        ASSERT_TRUE(v.ok()) << v.error().message;
        vocabulary_ = new Vocabulary(std::move(v).value());
    }
    static void TearDownTestSuite() {
        delete vocabulary_;
        delete images_;
    }

    void expectLoadError(const std::vector<std::uint8_t>& bytes, const std::string& what) {
        const std::string path = testing::scratchPath("bad.kvoc");
        writeBytes(path, bytes);
        auto v = Vocabulary::load(path);
        ASSERT_FALSE(v.ok()) << "loaded a file that should fail with: " << what;
        EXPECT_NE(v.error().message.find(path), std::string::npos) << v.error().message;
        EXPECT_NE(v.error().message.find(what), std::string::npos) << v.error().message;
    }

    static Vocabulary* vocabulary_;
    static std::vector<cv::Mat>* images_;
};

Vocabulary* VocabularyFileTest::vocabulary_ = nullptr;
std::vector<cv::Mat>* VocabularyFileTest::images_ = nullptr;

TEST_F(VocabularyFileTest, RoundTripKeepsContentIdentityAndTransforms) {
    const std::string path = testing::scratchPath("voc.kvoc");
    ASSERT_TRUE(vocabulary_->save(path).ok());
    auto loaded = Vocabulary::load(path);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_EQ(loaded->id(), vocabulary_->id());
    EXPECT_EQ(loaded->description(), "file test");
    EXPECT_EQ(loaded->data().parents, vocabulary_->data().parents);
    EXPECT_EQ(loaded->data().descriptors, vocabulary_->data().descriptors);
    EXPECT_EQ(loaded->data().weights, vocabulary_->data().weights);
    EXPECT_EQ(readBytes(path), VocabularyFile::serialise(vocabulary_->data()));
    for (const cv::Mat& d : *images_) {
        BowVector b1, b2;
        FeatureVector f1, f2;
        vocabulary_->transform(d, 1, b1, f1);
        loaded->transform(d, 1, b2, f2);
        EXPECT_EQ(b1, b2);
        EXPECT_EQ(f1, f2);
    }
    VocabularyFileHeader h;
    ASSERT_TRUE(VocabularyFile::read(path, &h).ok());
    EXPECT_EQ(h.checksum, vocabulary_->id());
    EXPECT_EQ(h.nodeCount, vocabulary_->nodeCount());
    EXPECT_EQ(h.wordCount, vocabulary_->wordCount());
    EXPECT_EQ(h.branching, 6);
    EXPECT_EQ(h.depth, 3);
    EXPECT_EQ(vocabulary_->idString().size(), 16u);
}

TEST_F(VocabularyFileTest, CorruptFileIsAChecksumError) {
    std::vector<std::uint8_t> bytes = VocabularyFile::serialise(vocabulary_->data());
    bytes[bytes.size() / 2] ^= 0x10;
    expectLoadError(bytes, "checksum mismatch");
    bytes = VocabularyFile::serialise(vocabulary_->data());
    bytes[16] = 7;  // branching, in the checksummed header
    expectLoadError(bytes, "checksum mismatch");
}

TEST_F(VocabularyFileTest, TruncatedFileSaysSo) {
    std::vector<std::uint8_t> bytes = VocabularyFile::serialise(vocabulary_->data());
    bytes.resize(bytes.size() - 44 * 3 - 5);
    expectLoadError(bytes, "truncated");
    bytes.resize(40);
    expectLoadError(bytes, "truncated");
    bytes = VocabularyFile::serialise(vocabulary_->data());
    bytes.push_back(0);
    expectLoadError(bytes, "trailing data");
}

TEST_F(VocabularyFileTest, ForeignFilesAreRejected) {
    expectLoadError({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13},
                    "not a kpnslam vocabulary");
    const std::string text = "# DBoW2 text vocabulary\n10 6 0 0\n";
    expectLoadError(std::vector<std::uint8_t>(text.begin(), text.end()),
                    "not a kpnslam vocabulary");
    expectLoadError({}, "not a kpnslam vocabulary");
    std::vector<std::uint8_t> bytes = VocabularyFile::serialise(vocabulary_->data());
    bytes[8] = 2;  // a future format version
    expectLoadError(bytes, "format version 2 is not supported");
}

TEST_F(VocabularyFileTest, MissingFileNamesThePath) {
    auto v = Vocabulary::load("/nonexistent/dir/voc.kvoc");
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().message.find("/nonexistent/dir/voc.kvoc"), std::string::npos);
    EXPECT_NE(v.error().message.find("cannot open"), std::string::npos);
    const auto saved = vocabulary_->save("/nonexistent/dir/voc.kvoc");
    ASSERT_FALSE(saved.ok());
    EXPECT_NE(saved.error().message.find("/nonexistent/dir/voc.kvoc"), std::string::npos);
}

}  // namespace
}  // namespace slam
