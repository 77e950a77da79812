// Fuzz target: a vocabulary file (slam-run --vocabulary, slamd's
// vocabulary): VocabularyFile::parse() then Vocabulary::create(), and, when
// both accept it, descriptors pushed down the tree. The checksum (bytes
// 56-63, over every other byte) is recomputed first so that mutations reach
// the structure checks. Oracle: an error naming the file, or a vocabulary
// whose lookups stay inside it.

#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

#include "fuzz_check.h"
#include "data/fnv1a.h"
#include "slam/vocab/bow_vector.h"
#include "slam/vocab/feature_vector.h"
#include "slam/vocab/vocabulary.h"
#include "slam/vocab/vocabulary_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    constexpr std::size_t kSumAt = 56;
    if (bytes.size() >= kSumAt + 8) {
        // As VocabularyFile computes it: every byte but the checksum's own.
        slam::detail::Fnv1a64 h;
        h.update(bytes.data(), kSumAt);
        h.update(bytes.data() + kSumAt + 8, bytes.size() - kSumAt - 8);
        const std::uint64_t sum = h.value();
        std::memcpy(bytes.data() + kSumAt, &sum, 8);  // little-endian, as the file
    }
    auto parsed = slam::VocabularyFile::parse(bytes, "fuzz.kvoc");
    if (!parsed) {
        FUZZ_CHECK(parsed.error().message.rfind("fuzz.kvoc", 0) == 0, "an error that does not name the file");
        return 0;
    }
    auto vocabulary = slam::Vocabulary::create(std::move(*parsed), "fuzz.kvoc");
    if (!vocabulary) {
        FUZZ_CHECK(vocabulary.error().message.find("fuzz.kvoc") != std::string::npos,
                   "an error that does not name the file");
        return 0;
    }
    // Descriptors from the input itself, so that they reach every branch.
    cv::Mat descriptors(8, 32, CV_8U);
    for (int i = 0; i < descriptors.rows * 32; ++i) descriptors.data[i] = size ? data[(i * 7) % size] : 0;
    const slam::BowVector bow = vocabulary->transform(descriptors);
    slam::BowVector grouped;
    slam::FeatureVector features;
    vocabulary->transform(descriptors, 2, grouped, features);
    const double s = vocabulary->score(bow, grouped);
    FUZZ_CHECK(s >= 0.0 && s <= 1.0 + 1e-9, "a similarity outside [0, 1]");
    return 0;
}
