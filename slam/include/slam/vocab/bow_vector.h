#pragma once
// Bag-of-words vector of one image: (word id, weight) pairs sorted by word id,
// L1-normalised, zero weights dropped. A sorted vector rather than a map so
// that scoring is a linear merge and copies are one allocation. Plain value
// type (thread-compatible).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace slam {

using WordId = std::uint32_t;

struct BowEntry {
    WordId word = 0;
    double weight = 0.0;
    bool operator==(const BowEntry&) const = default;
};

class BowVector {
public:
    BowVector() = default;

    // Sums contributions to the same word, drops non-positive weights, sorts
    // by word id and L1-normalises. The summation order is the input order,
    // so equal inputs give bit-identical vectors.
    static BowVector fromContributions(std::vector<BowEntry> contributions);

    const std::vector<BowEntry>& entries() const { return entries_; }
    std::vector<BowEntry>::const_iterator begin() const { return entries_.begin(); }
    std::vector<BowEntry>::const_iterator end() const { return entries_.end(); }
    std::size_t size() const { return entries_.size(); }
    bool empty() const { return entries_.empty(); }

    // Weight of a word, 0 when absent (binary search).
    double weight(WordId word) const;

    bool operator==(const BowVector&) const = default;

private:
    std::vector<BowEntry> entries_;
};

// DBoW2's L1 score on L1-normalised vectors: 1 - 0.5 * |a - b|_1, in [0, 1];
// 1 for identical vectors, 0 for vectors with no word in common.
double l1Score(const BowVector& a, const BowVector& b);

}  // namespace slam
