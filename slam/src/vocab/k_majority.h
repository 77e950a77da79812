#pragma once
// One k-majority clustering step of vocabulary training: splits a set of
// binary descriptors into at most k clusters (k-means++ seeding, Hamming
// assignment, per-bit majority centres). Private to training.

#include <cstdint>
#include <vector>

#include "binary_descriptor.h"
#include "slam/vocab/seeded_random.h"

namespace slam::vocab_detail {

struct Cluster {
    Descriptor centre{};
    std::vector<std::uint32_t> members;  // indices into the descriptor pool
};

class KMajority {
public:
    KMajority(int k, int maxIterations) : k_(k), maxIterations_(maxIterations) {}

    // Non-empty clusters of `members` (indices into `pool`), in a
    // deterministic order given `random`'s state. A set with at most k
    // distinct descriptors gives one cluster per distinct descriptor.
    std::vector<Cluster> cluster(const std::vector<Descriptor>& pool,
                                 const std::vector<std::uint32_t>& members,
                                 SeededRandom& random) const;

private:
    std::vector<Descriptor> seed(const std::vector<Descriptor>& pool,
                                 const std::vector<std::uint32_t>& members,
                                 SeededRandom& random) const;

    int k_;
    int maxIterations_;
};

}  // namespace slam::vocab_detail
