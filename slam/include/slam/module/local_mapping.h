#pragma once
// Local mapping: takes keyframes from tracking, in order, and grows and
// refines the map around them: point association and covisibility, culling
// of weak recent points, triangulation with neighbours, fusion of duplicates,
// local bundle adjustment and culling of redundant keyframes.
//
// Bound to one thread at a time; the pipeline serialises process() with
// tracking, so every keyframe sees the map as of its predecessors.

#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "slam/data/map.h"
#include "slam/optimize/bundle_adjuster.h"

namespace slam {

class PinholeCamera;
class PlaceRecognition;

struct LocalMappingParams {
    int triangulationNeighbours = 20;   // ORB-SLAM2 monocular
    int fuseNeighbours = 20;
    int fuseSecondNeighbours = 5;
    int baIterations = 5;
    int baRefineIterations = 10;
    // A local bundle adjustment for every n-th keyframe only (1: every one,
    // as ORB-SLAM2 when mapping keeps up). Adjustment is most of the CPU;
    // measured with n = 2 (slam-run --ba-every 2): KITTI-200 26.7 -> 16.9 s
    // CPU, ATE 0.893 -> 0.939 m; MH05 64.0 -> 40.9 s, ATE 0.0312 -> 0.0362 m.
    // A deterministic stand-in for ORB-SLAM2 aborting adjustments when
    // keyframes come faster than mapping, for boards that cannot keep up.
    int baEveryKeyFrames = 1;
    double redundantFraction = 0.9;     // keyframe culling
    bool localBundleAdjustment = true;
    bool cullKeyFrames = true;
    // Applying an adjustment also moves the keyframes and points created
    // while it was in flight (see propagateCorrections()).
    bool propagateLocalBa = true;
    // Triangulation candidates from the vocabulary's nodes (ORB-SLAM2)
    // instead of the epipolar band over the whole image. The band search was
    // a third of all CPU time on KITTI-200 (perf) when it walked grid cells;
    // indexed by line orientation it is about 12%. The shipped vocabulary,
    // trained on procedural images only, splits true matches across nodes:
    // measured, BoW candidates gave tracking median 68 vs 196 ms per frame on
    // KITTI-200 (before the index) but ATE 1.04 vs 0.89 m, and 0.041 vs
    // 0.031 m on MH05. Off by default until a vocabulary trained on real
    // imagery closes that gap.
    bool bowTriangulation = false;
};

// A local bundle adjustment, copied out of the map at a defined point so it
// can be solved on any thread (a LocalMapping replica) and applied back at a
// defined later frame: the result is a pure function of the copy, which keeps
// the whole run independent of where and when the solve happens.
struct BaJob {
    uint64_t keyFrameId = 0;
    // A global adjustment after a loop (module/global_bundle_adjustment.h)
    // rather than the local one of keyFrameId.
    bool global = false;
    uint64_t applyAtFrame = 0;  // applied before tracking this frame
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    BAOptions options;
    std::vector<BAPose> poses;
    std::vector<BAPoint> points;
    std::vector<BAObservation> observations;
    std::vector<uint64_t> poseIds;   // keyframe id per pose
    std::vector<uint64_t> pointIds;  // map point id per point
    // The map's next ids when the job was copied: keyframes and points from
    // these on were created while it was in flight.
    uint64_t firstNewKeyFrameId = 0;
    uint64_t firstNewPointId = 0;
};

// Appends a map point to a job with its observations by the job's poses
// (poseIndex: keyframe id -> pose index); a point no pose observes is left
// out. Returns whether it was added.
bool addBaPoint(BaJob& job, const MapPoint& mp, const std::map<uint64_t, int>& poseIndex, const ScaleLevels& levels);

// A keyframe pose changed by an adjustment: before and after.
using MovedKeyFrames = std::unordered_map<uint64_t, std::pair<SE3, SE3>>;

struct Propagated {
    int keyFrames = 0;
    int points = 0;
};

// Carries an adjustment's pose changes over to what the map gained while the
// adjustment was in flight: keyframes from firstKeyFrameId on that are not in
// `moved` keep their pose relative to their spanning-tree parent (and join
// `moved`), and points from firstPointId on that `skipPoint` does not claim
// keep their position relative to their reference keyframe (else the first
// moved keyframe observing them). ORB-SLAM2 merges a global adjustment so.
Propagated propagateCorrections(Map& map, const ScaleLevels& levels, MovedKeyFrames& moved, uint64_t firstKeyFrameId,
                                uint64_t firstPointId, const std::function<bool(uint64_t)>& skipPoint = {});

// Identifies a job among those in flight: a keyframe can have both a local
// and a global adjustment pending.
inline uint64_t baJobKey(uint64_t keyFrameId, bool global) { return keyFrameId * 2 + (global ? 1 : 0); }

struct BaSolution {
    uint64_t keyFrameId = 0;
    bool global = false;
    std::vector<BAPose> poses;
    std::vector<BAPoint> points;
    std::vector<char> outlierObservation;
};

// Solves a job (thread-safe: touches nothing but its arguments).
BaSolution solveBaJob(const BaJob& job);

// Erases from the map the observations the solution found to be outliers
// (keyframe and point both still good and still linked); returns how many.
int eraseOutlierObservations(Map& map, const BaJob& job, const BaSolution& sol);

struct LocalMappingStats {
    int newPoints = 0;
    int culledPoints = 0;
    int fusedPoints = 0;
    int culledKeyFrames = 0;
    int baOutliers = 0;
    int propagatedKeyFrames = 0;  // moved with their parent by an adjustment
    int propagatedPoints = 0;     // moved with their reference keyframe
};

class LocalMapping {
public:
    LocalMapping(Map& map, const ScaleLevels& levels, LocalMappingParams params);

    // The structural work for a new keyframe (association, covisibility,
    // point culling, triangulation, fusion, keyframe culling); returns the
    // local bundle adjustment to solve, if any.
    std::optional<BaJob> process(const KeyFramePtr& kf, uint64_t applyAtFrame);
    // Guides the triangulation search by vocabulary nodes (borrowed; null:
    // the epipolar band over the whole image).
    void setPlaceRecognition(const PlaceRecognition* places) { places_ = places; }
    // Writes a solved adjustment back: poses and positions of what is still
    // in the map, and removal of the outlier observations still present.
    int apply(const BaJob& job, const BaSolution& solution);

    const LocalMappingStats& totals() const { return totals_; }

private:
    void processNewKeyFrame(const KeyFramePtr& kf);
    int cullRecentPoints(const KeyFramePtr& kf);
    int createNewPoints(const KeyFramePtr& kf);
    int searchInNeighbours(const KeyFramePtr& kf);
    BaJob makeBaJob(const KeyFramePtr& kf) const;
    int cullKeyFrames(const KeyFramePtr& kf);

    Map& map_;
    const ScaleLevels& levels_;
    LocalMappingParams params_;
    const PlaceRecognition* places_ = nullptr;
    std::list<MapPointPtr> recentPoints_;
    LocalMappingStats totals_;
    uint64_t processed_ = 0;
};

}  // namespace slam
