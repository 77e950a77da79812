#pragma once
// Trains a vocabulary tree by hierarchical k-majority clustering (k-medians
// for binary descriptors): at each node, k seeds by k-means++ drawn from a
// seeded SeededRandom, assignment by Hamming distance (ties to the lower
// centre), centres updated by per-bit majority, until assignments settle or
// maxIterations. The children of a node are then clustered again, down to
// depth L. Word IDF weights are log(N / n_i) over the training images.
//
// Deterministic: the same descriptors, parameters and seed give a
// bit-identical vocabulary (and file). Single-threaded; reentrant.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kpn/result.h"
#include "slam/vocab/vocabulary.h"

namespace slam {

struct VocabularyParams {
    int branching = 10;       // k, 2..64
    int depth = 4;            // L, 1..8
    std::uint64_t seed = 1;   // k-means++ seeding
    int maxIterations = 25;   // per k-majority step
    std::string description;  // stored in the file
};

class VocabularyTrainer {
public:
    explicit VocabularyTrainer(const VocabularyParams& params);

    // One N x 32 CV_8U matrix per training image. Errors: bad parameters,
    // a matrix of another layout (names its index), no descriptors at all.
    kpn::Result<Vocabulary> train(const std::vector<cv::Mat>& imageDescriptors) const;

private:
    VocabularyParams params_;
};

}  // namespace slam
