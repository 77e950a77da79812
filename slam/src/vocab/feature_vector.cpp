#include "slam/vocab/feature_vector.h"

#include <algorithm>

namespace slam {

FeatureVector FeatureVector::fromPairs(std::vector<std::pair<NodeId, int>> pairs) {
    std::sort(pairs.begin(), pairs.end());
    FeatureVector fv;
    for (const auto& [node, feature] : pairs) {
        if (fv.nodes_.empty() || fv.nodes_.back().node != node) fv.nodes_.push_back({node, {}});
        fv.nodes_.back().features.push_back(feature);
    }
    return fv;
}

std::size_t FeatureVector::featureCount() const {
    std::size_t n = 0;
    for (const FeatureNode& node : nodes_) n += node.features.size();
    return n;
}

}  // namespace slam
