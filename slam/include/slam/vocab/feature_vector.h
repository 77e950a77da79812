#pragma once
// Feature vector of one image: for each vocabulary node at a chosen level
// (some levels above the words), the indices of the image's descriptors
// that fall under it. Two images' features are only compared when they share
// a node, which is what makes BoW-guided matching fast. Sorted by node id,
// indices ascending. Plain value type (thread-compatible).

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace slam {

using NodeId = std::uint32_t;

struct FeatureNode {
    NodeId node = 0;
    std::vector<int> features;
    bool operator==(const FeatureNode&) const = default;
};

class FeatureVector {
public:
    FeatureVector() = default;

    // Groups (node, feature index) pairs; any input order.
    static FeatureVector fromPairs(std::vector<std::pair<NodeId, int>> pairs);

    const std::vector<FeatureNode>& nodes() const { return nodes_; }
    std::vector<FeatureNode>::const_iterator begin() const { return nodes_.begin(); }
    std::vector<FeatureNode>::const_iterator end() const { return nodes_.end(); }
    std::size_t size() const { return nodes_.size(); }
    bool empty() const { return nodes_.empty(); }
    std::size_t featureCount() const;

    bool operator==(const FeatureVector&) const = default;

private:
    std::vector<FeatureNode> nodes_;
};

}  // namespace slam
