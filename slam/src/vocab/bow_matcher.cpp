#include "slam/vocab/bow_matcher.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "binary_descriptor.h"

namespace slam {

using vocab_detail::Descriptor;
using vocab_detail::hamming;
using vocab_detail::loadDescriptor;

BowMatcher::BowMatcher(const BowMatchParams& params) : params_(params) {}

namespace {

void checkIndices(const FeatureVector& fv, const cv::Mat& d, const std::vector<std::uint8_t>& mask,
                  const char* which) {
    vocab_detail::checkDescriptorMat(d, "BowMatcher::match");
    if (!mask.empty() && mask.size() != static_cast<std::size_t>(d.rows))
        throw std::invalid_argument(std::string("BowMatcher::match: ") + which + " mask has " +
                                    std::to_string(mask.size()) + " entries for " +
                                    std::to_string(d.rows) + " descriptors");
    for (const FeatureNode& n : fv)
        for (int i : n.features)
            if (i < 0 || i >= d.rows)
                throw std::invalid_argument(std::string("BowMatcher::match: ") + which +
                                            " feature vector names feature " + std::to_string(i) +
                                            " of " + std::to_string(d.rows) + " descriptors");
}

void checkAngles(const std::vector<float>& angles, const cv::Mat& d, const char* which) {
    if (!angles.empty() && angles.size() != static_cast<std::size_t>(d.rows))
        throw std::invalid_argument(std::string("BowMatcher::match: ") + which +
                                    " angle list has " + std::to_string(angles.size()) +
                                    " entries for " + std::to_string(d.rows) + " descriptors");
}

// ORB-SLAM2's ComputeThreeMaxima: the second and third bins count only
// with at least a tenth of the largest.
std::vector<bool> dominantBins(const std::vector<int>& counts) {
    std::vector<std::size_t> order(counts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return counts[a] > counts[b]; });
    std::vector<bool> keep(counts.size(), false);
    for (std::size_t r = 0; r < std::min<std::size_t>(3, order.size()); ++r)
        if (counts[order[r]] > 0 && (r == 0 || counts[order[r]] * 10 >= counts[order[0]]))
            keep[order[r]] = true;
    return keep;
}

}  // namespace

std::vector<DescriptorMatch> BowMatcher::match(
    const FeatureVector& features1, const cv::Mat& descriptors1, const FeatureVector& features2,
    const cv::Mat& descriptors2, const std::vector<std::uint8_t>& mask1,
    const std::vector<std::uint8_t>& mask2, const std::vector<float>& angles1,
    const std::vector<float>& angles2) const {
    checkIndices(features1, descriptors1, mask1, "first");
    checkIndices(features2, descriptors2, mask2, "second");
    checkAngles(angles1, descriptors1, "first");
    checkAngles(angles2, descriptors2, "second");

    std::vector<DescriptorMatch> candidates;
    auto n1 = features1.begin();
    auto n2 = features2.begin();
    std::vector<Descriptor> second;
    while (n1 != features1.end() && n2 != features2.end()) {
        if (n1->node < n2->node) {
            ++n1;
            continue;
        }
        if (n2->node < n1->node) {
            ++n2;
            continue;
        }
        second.clear();
        for (int j : n2->features)
            second.push_back(loadDescriptor(descriptors2.ptr<std::uint8_t>(j)));
        for (int i : n1->features) {
            if (!mask1.empty() && !mask1[static_cast<std::size_t>(i)]) continue;
            const Descriptor d = loadDescriptor(descriptors1.ptr<std::uint8_t>(i));
            int best = std::numeric_limits<int>::max(), secondBest = best, bestIndex = -1;
            for (std::size_t k = 0; k < second.size(); ++k) {
                const int j = n2->features[k];
                if (!mask2.empty() && !mask2[static_cast<std::size_t>(j)]) continue;
                const int dist = hamming(d, second[k]);
                if (dist < best) {
                    secondBest = best;
                    best = dist;
                    bestIndex = j;
                } else if (dist < secondBest) {
                    secondBest = dist;
                }
            }
            if (bestIndex < 0 || best > params_.maxDistance) continue;
            // A lone candidate has no second best and passes, as in ORB-SLAM2.
            if (secondBest != std::numeric_limits<int>::max() &&
                !(best < params_.ratio * secondBest))
                continue;
            candidates.push_back({i, bestIndex, best});
        }
        ++n1;
        ++n2;
    }

    // One-to-one: the closest pair claims a feature of the second image first;
    // ties go to the lower first index, so the result never depends on order.
    std::sort(candidates.begin(), candidates.end(),
              [](const DescriptorMatch& a, const DescriptorMatch& b) {
                  if (a.distance != b.distance) return a.distance < b.distance;
                  return a.index1 < b.index1;
              });
    std::vector<DescriptorMatch> matches;
    std::vector<bool> used2(static_cast<std::size_t>(descriptors2.rows), false);
    for (const DescriptorMatch& m : candidates) {
        if (used2[static_cast<std::size_t>(m.index2)]) continue;
        used2[static_cast<std::size_t>(m.index2)] = true;
        matches.push_back(m);
    }
    if (!angles1.empty() && !angles2.empty() && params_.orientationBins > 0) {
        const int bins = params_.orientationBins;
        auto binOf = [&](const DescriptorMatch& m) {
            float rot = angles1[static_cast<std::size_t>(m.index1)] -
                        angles2[static_cast<std::size_t>(m.index2)];
            if (rot < 0.0f) rot += 360.0f;
            const int bin = static_cast<int>(rot * static_cast<float>(bins) / 360.0f);
            return static_cast<std::size_t>(std::clamp(bin, 0, bins - 1));
        };
        std::vector<int> counts(static_cast<std::size_t>(bins), 0);
        for (const DescriptorMatch& m : matches) ++counts[binOf(m)];
        const std::vector<bool> keep = dominantBins(counts);
        std::erase_if(matches, [&](const DescriptorMatch& m) { return !keep[binOf(m)]; });
    }
    std::sort(
        matches.begin(), matches.end(),
        [](const DescriptorMatch& a, const DescriptorMatch& b) { return a.index1 < b.index1; });
    return matches;
}

}  // namespace slam
