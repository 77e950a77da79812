#include <climits>

#include "match/matcher_checks.h"
#include "slam/match/orb_matcher.h"

namespace slam {

std::vector<FuseMatch> fuse(const std::vector<ProjectionQuery>& queries,
                            const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                            const FeatureGrid& grid, const std::vector<float>& invLevelSigma2,
                            const std::vector<float>* levelScale, int thLow, float chi2) {
    std::vector<FuseMatch> out(queries.size());
    if (!detail::validFeatures("fuse", kps, desc)) return out;
    if (invLevelSigma2.empty()) {
        KPN_LOG_ERROR("match") << "fuse: invLevelSigma2 must not be empty";
        return out;
    }
    for (size_t q = 0; q < queries.size(); ++q) {
        const ProjectionQuery& query = queries[q];
        if (query.descriptor == nullptr) continue;
        const int level = query.predictedLevel;
        const float r = query.radius * detail::levelValue(levelScale, level);
        int bestDist = INT_MAX, bestIdx = -1;
        // One level finer than predicted is allowed, as ORB-SLAM2: the
        // predicted level rounds the scale, the finer level is the safe side.
        for (size_t i : grid.featuresInArea(query.uv.x(), query.uv.y(), r, level - 1, level)) {
            const cv::KeyPoint& kp = kps[i];
            const float ex = query.uv.x() - kp.pt.x, ey = query.uv.y() - kp.pt.y;
            if ((ex * ex + ey * ey) * detail::levelValue(&invLevelSigma2, kp.octave) > chi2)
                continue;
            const int dist =
                descriptorDistance(query.descriptor, desc.ptr<uint8_t>(static_cast<int>(i)));
            if (dist < bestDist) {
                bestDist = dist;
                bestIdx = static_cast<int>(i);
            }
        }
        if (bestIdx >= 0 && bestDist <= thLow) out[q] = {bestIdx, bestDist};
    }
    return out;
}

}  // namespace slam
