#pragma once
// Local mapping: takes keyframes from tracking, in order, and grows and
// refines the map around them: point association and covisibility, culling
// of weak recent points, triangulation with neighbours, fusion of duplicates,
// local bundle adjustment and culling of redundant keyframes.
//
// Bound to one thread at a time; the pipeline serialises process() with
// tracking, so every keyframe sees the map as of its predecessors.

#include <cstdint>
#include <list>
#include <vector>

#include "slam/data/map.h"

namespace slam {

class PinholeCamera;

struct LocalMappingParams {
    int triangulationNeighbours = 20;   // ORB-SLAM2 monocular
    int fuseNeighbours = 20;
    int fuseSecondNeighbours = 5;
    int baIterations = 5;
    int baRefineIterations = 10;
    double redundantFraction = 0.9;     // keyframe culling
    bool localBundleAdjustment = true;
    bool cullKeyFrames = true;
};

struct LocalMappingStats {
    int newPoints = 0;
    int culledPoints = 0;
    int fusedPoints = 0;
    int culledKeyFrames = 0;
    int baOutliers = 0;
};

class LocalMapping {
public:
    LocalMapping(Map& map, const ScaleLevels& levels, LocalMappingParams params);

    LocalMappingStats process(const KeyFramePtr& kf);

    const LocalMappingStats& totals() const { return totals_; }

private:
    void processNewKeyFrame(const KeyFramePtr& kf);
    int cullRecentPoints(const KeyFramePtr& kf);
    int createNewPoints(const KeyFramePtr& kf);
    int searchInNeighbours(const KeyFramePtr& kf);
    int localBundleAdjustment(const KeyFramePtr& kf);
    int cullKeyFrames(const KeyFramePtr& kf);

    Map& map_;
    const ScaleLevels& levels_;
    LocalMappingParams params_;
    std::list<MapPointPtr> recentPoints_;
    LocalMappingStats totals_;
};

}  // namespace slam
