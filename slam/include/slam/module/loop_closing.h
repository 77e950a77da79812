#pragma once
// Loop closing (Mur-Artal et al., T-RO 2015 §VII and ORB-SLAM2): for each
// keyframe local mapping has processed, look for a place seen long before
// (BoW candidates scoring above the keyframe's own covisible neighbours,
// consistent over several consecutive keyframes), estimate the similarity
// between the two (Sim(3) RANSAC over BoW matches, guided matching,
// refinement: monocular scale drift is part of it), and, when enough points
// agree, correct the loop: move the keyframes around the current one and
// their points by the similarity, fuse the duplicated points, link the two
// sides in the covisibility graph and spread the correction along the loop by
// optimising the essential graph over Sim(3).
//
// detect() only reads the map; correct() writes it. The pipeline calls both
// in its sequential part, so a loop is closed at a defined keyframe and the
// result does not depend on thread timing.

#include <cstdint>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "slam/data/keyframe.h"
#include "slam/data/map.h"
#include "slam/data/map_point.h"
#include "slam/data/scale_levels.h"
#include "slam/geometry/se3.h"
#include "slam/module/place_recognition.h"

namespace slam {

struct LoopClosingParams {
    bool enabled = true;
    int minKeyFrames = 10;           // in the map before loops are searched
    int keyFramesAfterLoop = 10;     // no new loop this soon after one
    int consistency = 3;             // consecutive keyframes agreeing on a place
    int minBowMatches = 20;          // to try a candidate's Sim(3)
    int minSim3Inliers = 20;         // after refinement
    int minLoopMatches = 40;         // after projecting the loop's points
    int essentialMinWeight = 100;    // covisibility edges kept in the essential graph
    int poseGraphIterations = 20;
    uint64_t seed = 0;
};

// A detected loop, ready to correct.
struct LoopCandidate {
    KeyFramePtr current, loop;
    Sim3 Scw;  // the current keyframe's corrected pose (world -> camera, with scale)
    Sim3 S12;  // current <- loop keyframe
    // Per feature of the current keyframe: the loop-side point matched to it.
    std::vector<MapPointPtr> matched;
    // The points of the loop keyframe and its covisible neighbours.
    std::vector<MapPointPtr> loopPoints;
    int matches = 0;
};

struct LoopReport {
    uint64_t currentKeyFrame = 0, loopKeyFrame = 0;
    int matches = 0;
    double scale = 1.0;         // of the similarity, current <- loop
    int correctedKeyFrames = 0; // moved directly by the similarity
    int fusedPoints = 0;
    int graphKeyFrames = 0, graphEdges = 0;
    double drift = 0.0;         // how far the current keyframe moved (map units)
};

class LoopClosing {
public:
    LoopClosing(Map& map, PlaceRecognition& places, const ScaleLevels& levels, LoopClosingParams params);

    // `kf` is indexed in `places` already. Returns a loop to close, if any.
    std::optional<LoopCandidate> detect(const KeyFramePtr& kf);
    LoopReport correct(const LoopCandidate& loop);

    // The map was cleared: forget the consistency groups.
    void reset();
    int loopsClosed() const { return loopsClosed_; }
    const LoopClosingParams& params() const { return params_; }

private:
    std::vector<KeyFramePtr> consistentCandidates(const KeyFramePtr& kf);
    std::optional<LoopCandidate> computeSim3(const KeyFramePtr& kf, const std::vector<KeyFramePtr>& candidates);
    int searchBySim3(const KeyFrame& kf1, const KeyFrame& kf2, std::vector<MapPointPtr>& matches12,
                     const Sim3& S12, double th) const;
    int searchByProjection(const KeyFrame& kf, const Sim3& Scw, const std::vector<MapPointPtr>& points,
                           std::vector<MapPointPtr>& matched, double th) const;
    void fuseLoopPoints(const std::vector<std::pair<KeyFramePtr, Sim3>>& corrected,
                        const std::vector<MapPointPtr>& loopPoints, LoopReport& report);

    Map& map_;
    PlaceRecognition& places_;
    const ScaleLevels& levels_;
    LoopClosingParams params_;
    // Groups of keyframes (a candidate and its neighbours) seen for the
    // previous keyframe, with how many consecutive keyframes saw them.
    std::vector<std::pair<std::set<uint64_t>, int>> groups_;
    uint64_t lastLoopKeyFrame_ = 0;
    bool anyLoop_ = false;
    int loopsClosed_ = 0;
};

}  // namespace slam
