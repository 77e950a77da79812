#include <climits>

#include "match/matcher_checks.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"

namespace slam {
namespace {

struct Best {
    int idx = -1, dist = INT_MAX, level = -1;
    int secondDist = INT_MAX, secondLevel = -1;
};

// Best and second best free feature around (u, v) at levels
// [minLevel, maxLevel] (minLevel < 0: unbounded).
Best closest(const uint8_t* query, float u, float v, float r, int minLevel, int maxLevel,
             const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc, const FeatureGrid& grid,
             const std::vector<char>& taken) {
    Best b;
    for (size_t i : grid.featuresInArea(u, v, r, minLevel, maxLevel)) {
        if (taken[i]) continue;
        const int dist = descriptorDistance(query, desc.ptr<uint8_t>(static_cast<int>(i)));
        const int level = kps[i].octave;
        if (dist < b.dist) {
            b.secondDist = b.dist;
            b.secondLevel = b.level;
            b.dist = dist;
            b.level = level;
            b.idx = static_cast<int>(i);
        } else if (dist < b.secondDist) {
            b.secondDist = dist;
            b.secondLevel = level;
        }
    }
    return b;
}

std::vector<char> takenMask(const std::vector<char>& alreadyMatched, size_t n) {
    return alreadyMatched.empty() ? std::vector<char>(n, 0) : alreadyMatched;
}

}  // namespace

int searchByProjection(const std::vector<ProjectionQuery>& queries,
                       const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                       const FeatureGrid& grid, const std::vector<char>& alreadyMatched,
                       std::vector<int>& matchOfQuery, float nnRatio, int thHigh,
                       const std::vector<float>* levelScale) {
    constexpr const char* kWhere = "searchByProjection";
    matchOfQuery.assign(queries.size(), -1);
    if (!detail::validFeatures(kWhere, kps, desc) ||
        !detail::validMask(kWhere, "alreadyMatched", alreadyMatched, kps.size()))
        return 0;
    std::vector<char> taken = takenMask(alreadyMatched, kps.size());

    int count = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
        const ProjectionQuery& query = queries[q];
        if (query.descriptor == nullptr) continue;
        const int level = query.predictedLevel;
        const float r = query.radius * detail::levelValue(levelScale, level);
        const Best b = closest(query.descriptor, query.uv.x(), query.uv.y(), r, level - 1,
                               level + 1, kps, desc, grid, taken);
        if (b.idx < 0 || b.dist > thHigh) continue;
        // Across levels the second best is usually the same corner seen at
        // another scale, so the ratio only discriminates within a level.
        if (b.level == b.secondLevel &&
            static_cast<float>(b.dist) > nnRatio * static_cast<float>(b.secondDist))
            continue;
        matchOfQuery[q] = b.idx;
        taken[static_cast<size_t>(b.idx)] = 1;
        ++count;
    }
    return count;
}

int searchByProjectionWithRotation(const std::vector<TrackedQuery>& queries,
                                   const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                                   const FeatureGrid& grid, const std::vector<char>& alreadyMatched,
                                   std::vector<int>& matchOfQuery, int thHigh,
                                   bool checkOrientation, const std::vector<float>* levelScale) {
    constexpr const char* kWhere = "searchByProjectionWithRotation";
    matchOfQuery.assign(queries.size(), -1);
    if (!detail::validFeatures(kWhere, kps, desc) ||
        !detail::validMask(kWhere, "alreadyMatched", alreadyMatched, kps.size()))
        return 0;
    std::vector<char> taken = takenMask(alreadyMatched, kps.size());

    RotationHistogram histogram;
    int count = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
        const TrackedQuery& query = queries[q];
        if (query.descriptor == nullptr) continue;
        const int level = query.octave;
        const float r = query.radius * detail::levelValue(levelScale, level);
        const Best b = closest(query.descriptor, query.uv.x(), query.uv.y(), r, level - 1,
                               level + 1, kps, desc, grid, taken);
        if (b.idx < 0 || b.dist > thHigh) continue;
        matchOfQuery[q] = b.idx;
        taken[static_cast<size_t>(b.idx)] = 1;
        ++count;
        if (checkOrientation)
            histogram.add(query.angle - kps[static_cast<size_t>(b.idx)].angle, static_cast<int>(q));
    }
    if (checkOrientation) {
        for (int q : histogram.rejected()) {
            matchOfQuery[static_cast<size_t>(q)] = -1;
            --count;
        }
    }
    return count;
}

}  // namespace slam
