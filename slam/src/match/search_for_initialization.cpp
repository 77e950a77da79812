#include <climits>

#include "match/matcher_checks.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"

namespace slam {

int searchForInitialization(const std::vector<cv::KeyPoint>& kps1, const cv::Mat& desc1,
                            const std::vector<cv::KeyPoint>& kps2, const cv::Mat& desc2,
                            const FeatureGrid& grid2, std::vector<cv::Point2f>& prevMatched,
                            std::vector<int>& matches12, float nnRatio, bool checkOrientation,
                            int windowSize) {
    constexpr const char* kWhere = "searchForInitialization";
    matches12.assign(kps1.size(), -1);
    if (!detail::validFeatures(kWhere, kps1, desc1) || !detail::validFeatures(kWhere, kps2, desc2))
        return 0;
    if (prevMatched.size() != kps1.size()) {
        KPN_LOG_ERROR("match") << kWhere << ": prevMatched has " << prevMatched.size()
                               << " entries, expected " << kps1.size();
        return 0;
    }

    std::vector<int> matches21(kps2.size(), -1);
    std::vector<int> matchedDistance(kps2.size(), INT_MAX);
    const float window = static_cast<float>(windowSize);
    for (size_t i1 = 0; i1 < kps1.size(); ++i1) {
        // Only the finest level: initialisation needs precise positions, and
        // level 0 holds the most features.
        if (kps1[i1].octave > 0) continue;
        const uint8_t* d1 = desc1.ptr<uint8_t>(static_cast<int>(i1));
        int bestDist = INT_MAX, secondDist = INT_MAX, bestIdx = -1;
        for (size_t i2 : grid2.featuresInArea(prevMatched[i1].x, prevMatched[i1].y, window, 0, 0)) {
            const int dist = descriptorDistance(d1, desc2.ptr<uint8_t>(static_cast<int>(i2)));
            // A frame-2 feature already holding an equal or closer match
            // cannot be taken over.
            if (matchedDistance[i2] <= dist) continue;
            if (dist < bestDist) {
                secondDist = bestDist;
                bestDist = dist;
                bestIdx = static_cast<int>(i2);
            } else if (dist < secondDist) {
                secondDist = dist;
            }
        }
        if (bestIdx < 0 || bestDist > TH_LOW) continue;
        if (!(static_cast<float>(bestDist) < nnRatio * static_cast<float>(secondDist))) continue;
        const size_t i2 = static_cast<size_t>(bestIdx);
        if (matches21[i2] >= 0) matches12[static_cast<size_t>(matches21[i2])] = -1;
        matches12[i1] = bestIdx;
        matches21[i2] = static_cast<int>(i1);
        matchedDistance[i2] = bestDist;
    }

    if (checkOrientation) {
        // Votes from the final matches only: a match taken over later must
        // not weigh on the histogram.
        RotationHistogram histogram;
        for (size_t i1 = 0; i1 < kps1.size(); ++i1) {
            if (matches12[i1] < 0) continue;
            histogram.add(kps1[i1].angle - kps2[static_cast<size_t>(matches12[i1])].angle,
                          static_cast<int>(i1));
        }
        for (int i1 : histogram.rejected()) matches12[static_cast<size_t>(i1)] = -1;
    }

    int count = 0;
    for (size_t i1 = 0; i1 < kps1.size(); ++i1) {
        if (matches12[i1] < 0) continue;
        prevMatched[i1] = kps2[static_cast<size_t>(matches12[i1])].pt;
        ++count;
    }
    return count;
}

}  // namespace slam
