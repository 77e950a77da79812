#pragma once
// The plain content of a vocabulary tree, as trained or as read from a file,
// before it is validated and indexed by Vocabulary::create(). Nodes are in
// breadth-first order: node 0 is the root, every node's children are
// contiguous and the parents are non-decreasing, so the tree is fully given by
// the parent of each node. Leaves are the words, numbered in node order.

#include <cstdint>
#include <string>
#include <vector>

namespace slam {

// Ids as stored in the file; new schemes get new ids, old ids never change.
enum class Weighting : std::uint32_t { TfIdf = 0 };
enum class Scoring : std::uint32_t { L1 = 0 };

struct VocabularyData {
    static constexpr std::uint32_t kNoParent = 0xffffffffu;
    static constexpr int kDescriptorBytes = 32;  // 256-bit ORB

    int branching = 10;  // k
    int depth = 4;       // L: words are at most L levels below the root
    Weighting weighting = Weighting::TfIdf;
    Scoring scoring = Scoring::L1;
    std::uint32_t trainingImages = 0;  // N of the IDF log(N / n_i)
    std::string description;           // free text: how and on what it was trained

    std::vector<std::uint32_t> parents;     // per node; kNoParent for the root
    std::vector<std::uint8_t> descriptors;  // per node, kDescriptorBytes each
    std::vector<double> weights;            // per node; IDF on leaves, 0 inside

    std::size_t nodeCount() const { return parents.size(); }
};

}  // namespace slam
