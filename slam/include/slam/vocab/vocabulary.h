#pragma once
// Hierarchical k-majority vocabulary tree for 256-bit ORB descriptors
// (DBoW2-style): a descriptor descends from the root to the child with the
// smallest Hamming distance at each level, and the leaf it reaches is its
// word. Words carry TF-IDF weights learned from the training images.
//
// Immutable after creation, so one instance may be shared by every thread
// (tracking, local mapping, loop closing) without locking.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kpn/result.h"
#include "slam/vocab/bow_vector.h"
#include "slam/vocab/feature_vector.h"
#include "slam/vocab/vocabulary_data.h"

namespace slam {

// The largest word weight a vocabulary may carry: IDF weights are
// ln(N / n_i) <= ln N, and with this bound a BoW vector's L1 sum stays
// finite for any feature count.
inline constexpr double kMaxWordWeight = 1e6;

class Vocabulary {
public:
    // Validates the tree (breadth-first order, at most k children per node,
    // depth <= L, weights in [0, kMaxWordWeight]) and indexes it. `name` is used
    // in error messages (usually the file path).
    static kpn::Result<Vocabulary> create(VocabularyData data, const std::string& name);

    static kpn::Result<Vocabulary> load(const std::string& path);
    kpn::Status save(const std::string& path) const;

    // Descriptors: N x 32 CV_8U, one ORB descriptor per row (N may be 0).
    // Throws std::invalid_argument for any other layout (a caller bug).
    BowVector transform(const cv::Mat& descriptors) const;

    // Also fills the feature vector with, for each descriptor i, the node
    // `levelsUp` levels above the leaves (level depth() - levelsUp, clamped
    // to the root) on its path; a word shallower than that level stands for
    // itself. levelsUp = 0 groups by word.
    void transform(const cv::Mat& descriptors, int levelsUp, BowVector& bow,
                   FeatureVector& features) const;

    // Word of one descriptor (32 bytes).
    WordId wordOf(const std::uint8_t* descriptor) const;

    // Similarity of two BoW vectors of this vocabulary, in [0, 1].
    double score(const BowVector& a, const BowVector& b) const;

    int branching() const { return data_.branching; }
    int depth() const { return data_.depth; }
    std::size_t nodeCount() const { return data_.nodeCount(); }
    std::size_t wordCount() const { return nodeOfWord_.size(); }
    Weighting weighting() const { return data_.weighting; }
    Scoring scoring() const { return data_.scoring; }
    std::uint32_t trainingImages() const { return data_.trainingImages; }
    const std::string& description() const { return data_.description; }
    double wordWeight(WordId word) const { return data_.weights[nodeOfWord_[word]]; }
    NodeId nodeOfWord(WordId word) const { return nodeOfWord_[word]; }
    int levelOf(NodeId node) const { return level_[node]; }

    // Identity: the checksum of the file holding this vocabulary.
    std::uint64_t id() const { return id_; }
    std::string idString() const;

    const VocabularyData& data() const { return data_; }

private:
    using Descriptor = std::array<std::uint64_t, 4>;
    static constexpr std::uint32_t kNoWord = 0xffffffffu;

    Vocabulary() = default;
    // create() with the id already known (the checksum of the file read).
    static kpn::Result<Vocabulary> build(VocabularyData data, const std::string& name,
                                         std::uint64_t id);
    // Descends to the leaf; returns the leaf node and sets `levelNode` to the
    // node at `level` on the path (or the leaf when it is shallower).
    NodeId descend(const Descriptor& d, int level, NodeId& levelNode) const;
    void checkDescriptors(const cv::Mat& descriptors) const;

    VocabularyData data_;
    std::vector<Descriptor> nodeDescriptors_;
    std::vector<std::uint32_t> firstChild_;
    std::vector<std::uint32_t> childCount_;
    std::vector<std::uint8_t> level_;
    std::vector<std::uint32_t> wordOfNode_;
    std::vector<NodeId> nodeOfWord_;
    std::uint64_t id_ = 0;
};

}  // namespace slam

namespace slam {

// The vocabulary to use when none is named: $KPNSLAM_VOCABULARY if set, else
// the installed one (/etc/kpnslam/vocab/orb_vocab.kvoc under the install
// prefix's sysconfdir) if present, else the source tree's.
std::string defaultVocabularyPath();

}  // namespace slam
