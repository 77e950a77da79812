#include "slam/vocab/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "binary_descriptor.h"
#include "slam/vocab/vocabulary_file.h"

namespace slam {

using vocab_detail::hamming;
using vocab_detail::loadDescriptor;

kpn::Result<Vocabulary> Vocabulary::create(VocabularyData data, const std::string& name) {
    const std::uint64_t id = VocabularyFile::checksum(data);
    return build(std::move(data), name, id);
}

kpn::Result<Vocabulary> Vocabulary::build(VocabularyData data, const std::string& name,
                                          std::uint64_t id) {
    auto bad = [&](const std::string& what) { return kpn::Error(name + ": " + what); };
    if (data.branching < 2 || data.branching > 64)
        return bad("branching k = " + std::to_string(data.branching) + ", expected 2..64");
    if (data.depth < 1 || data.depth > 16)
        return bad("depth L = " + std::to_string(data.depth) + ", expected 1..16");
    const std::size_t n = data.nodeCount();
    if (n == 0) return bad("no nodes; a vocabulary has at least a root");
    if (n > 0xfffffff0u) return bad("too many nodes (" + std::to_string(n) + ")");
    if (data.descriptors.size() != n * VocabularyData::kDescriptorBytes || data.weights.size() != n)
        return bad("descriptor or weight arrays do not match the node count " + std::to_string(n));
    if (data.parents[0] != VocabularyData::kNoParent)
        return bad("node 0 must be the root (parent 0xffffffff), has parent " +
                   std::to_string(data.parents[0]));

    Vocabulary v;
    v.firstChild_.assign(n, 0);
    v.childCount_.assign(n, 0);
    v.level_.assign(n, 0);
    for (std::size_t i = 1; i < n; ++i) {
        const std::uint32_t p = data.parents[i];
        if (p >= i)
            return bad("node " + std::to_string(i) + " has parent " + std::to_string(p) +
                       ", expected a lower node id (breadth-first order)");
        if (i > 1 && p < data.parents[i - 1])
            return bad("node " + std::to_string(i) + " has parent " + std::to_string(p) +
                       " after a child of node " + std::to_string(data.parents[i - 1]) +
                       "; children must be contiguous (breadth-first order)");
        if (v.childCount_[p] == 0) v.firstChild_[p] = static_cast<std::uint32_t>(i);
        if (++v.childCount_[p] > static_cast<std::uint32_t>(data.branching))
            return bad("node " + std::to_string(p) +
                       " has more than k = " + std::to_string(data.branching) + " children");
        v.level_[i] = static_cast<std::uint8_t>(v.level_[p] + 1);
        if (v.level_[i] > data.depth)
            return bad("node " + std::to_string(i) + " lies at level " +
                       std::to_string(v.level_[i]) +
                       ", deeper than L = " + std::to_string(data.depth));
    }
    v.nodeDescriptors_.resize(n);
    v.wordOfNode_.assign(n, kNoWord);
    for (std::size_t i = 0; i < n; ++i) {
        // IDF weights are ln(N / n_i) <= ln N; the bound keeps a BoW
        // vector's L1 sum finite for any feature count (2^31 x 1e6).
        if (!(data.weights[i] >= 0.0 && data.weights[i] <= kMaxWordWeight)) {
            std::ostringstream w;
            w << "node " << i << " has weight " << data.weights[i] << ", expected a finite value in [0, "
              << kMaxWordWeight << "]";
            return bad(w.str());
        }
        v.nodeDescriptors_[i] =
            loadDescriptor(&data.descriptors[i * VocabularyData::kDescriptorBytes]);
        if (v.childCount_[i] == 0) {
            v.wordOfNode_[i] = static_cast<std::uint32_t>(v.nodeOfWord_.size());
            v.nodeOfWord_.push_back(static_cast<NodeId>(i));
        }
    }
    v.id_ = id;
    v.data_ = std::move(data);
    return v;
}

kpn::Result<Vocabulary> Vocabulary::load(const std::string& path) {
    VocabularyFileHeader header;
    auto data = VocabularyFile::read(path, &header);
    if (!data) return data.error();
    return build(std::move(data).value(), path, header.checksum);
}

kpn::Status Vocabulary::save(const std::string& path) const {
    return VocabularyFile::write(path, data_);
}

std::string Vocabulary::idString() const {
    return vocabularyIdString(id_);
}

NodeId Vocabulary::descend(const Descriptor& d, int level, NodeId& levelNode) const {
    NodeId node = 0;
    levelNode = 0;
    while (childCount_[node] != 0) {
        const std::uint32_t first = firstChild_[node];
        const std::uint32_t last = first + childCount_[node];
        NodeId best = first;
        int bestDistance = hamming(d, nodeDescriptors_[first]);
        for (std::uint32_t c = first + 1; c < last; ++c) {
            const int dist = hamming(d, nodeDescriptors_[c]);
            if (dist < bestDistance) {
                bestDistance = dist;
                best = c;
            }
        }
        node = best;
        if (level_[node] <= level) levelNode = node;
    }
    return node;
}

void Vocabulary::checkDescriptors(const cv::Mat& descriptors) const {
    vocab_detail::checkDescriptorMat(descriptors, "Vocabulary::transform");
}

WordId Vocabulary::wordOf(const std::uint8_t* descriptor) const {
    NodeId unused;
    return wordOfNode_[descend(loadDescriptor(descriptor), 0, unused)];
}

BowVector Vocabulary::transform(const cv::Mat& descriptors) const {
    checkDescriptors(descriptors);
    std::vector<BowEntry> contributions;
    contributions.reserve(static_cast<std::size_t>(descriptors.rows));
    NodeId unused;
    for (int i = 0; i < descriptors.rows; ++i) {
        const NodeId leaf = descend(loadDescriptor(descriptors.ptr<std::uint8_t>(i)), 0, unused);
        contributions.push_back({wordOfNode_[leaf], data_.weights[leaf]});
    }
    return BowVector::fromContributions(std::move(contributions));
}

void Vocabulary::transform(const cv::Mat& descriptors, int levelsUp, BowVector& bow,
                           FeatureVector& features) const {
    checkDescriptors(descriptors);
    const int level = std::max(0, data_.depth - std::max(0, levelsUp));
    std::vector<BowEntry> contributions;
    std::vector<std::pair<NodeId, int>> pairs;
    contributions.reserve(static_cast<std::size_t>(descriptors.rows));
    pairs.reserve(static_cast<std::size_t>(descriptors.rows));
    for (int i = 0; i < descriptors.rows; ++i) {
        NodeId levelNode;
        const NodeId leaf =
            descend(loadDescriptor(descriptors.ptr<std::uint8_t>(i)), level, levelNode);
        contributions.push_back({wordOfNode_[leaf], data_.weights[leaf]});
        pairs.emplace_back(levelNode, i);
    }
    bow = BowVector::fromContributions(std::move(contributions));
    features = FeatureVector::fromPairs(std::move(pairs));
}

double Vocabulary::score(const BowVector& a, const BowVector& b) const {
    switch (data_.scoring) {
        case Scoring::L1:
            return l1Score(a, b);
    }
    return l1Score(a, b);
}

}  // namespace slam
