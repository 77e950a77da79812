#pragma once
// Tracking: the sequential, per-frame part of the SLAM front end. Given a
// frame whose features were already extracted (the order-independent part,
// done by any replica), it estimates the pose against the map: monocular
// initialisation, constant-velocity motion model, reference-keyframe
// fallback, local-map tracking, relocalisation, and the keyframe decision.
//
// Bound to one thread at a time; reads and writes the map only inside
// track(), which the pipeline serialises with local mapping.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slam/data/frame.h"
#include "slam/data/map.h"

namespace slam {

class PinholeCamera;
class PlaceRecognition;

enum class TrackingState { NotInitialized, Ok, Lost };
const char* toString(TrackingState s);

// The accepted range of TrackingParams::refRatio, one definition for every
// front end that sets it (slam-run, slam-bench, slamd's daemon.ref_ratio).
// Below 0.05 a keyframe waits until tracking has all but lost the map.
inline constexpr double kMinRefRatio = 0.05;
inline constexpr double kMaxRefRatio = 1.0;
inline bool validRefRatio(double r) { return r >= kMinRefRatio && r <= kMaxRefRatio; }

// The smallest bound on the map (SlamConfig::maxKeyFrames) the front ends
// accept besides 0 (none): above the map reset's resetKeyFrames, and a map
// of fewer keyframes carries tracking hardly past its start.
inline constexpr int kMinMapKeyFrames = 10;

struct TrackingParams {
    int minInitFeatures = 100;    // features a frame needs to start initialisation
    int minInitMatches = 100;     // matches between the two initial frames
    // Both keyframe rates follow the camera's frame rate: setCameraRate().
    // The defaults are a 20 Hz camera's.
    int maxFramesBetweenKeyFrames = 20;  // a second (ORB-SLAM2: mMaxFrames = fps)
    // ORB-SLAM2 inserts a keyframe only while local mapping is idle, which
    // depends on timing; here mapping counts as busy for a fixed time of the
    // sequence after a keyframe (kMappingBusySeconds), which no timing
    // changes. Measured (2000/1000 features, MH05 ATE as the mean of seeds
    // 0-4 since single runs spread by +-15 %):
    //   gap  KITTI-200 (10 Hz) keyframes / ATE   MH05-seg (20 Hz) keyframes / ATE / CPU
    //    1   197 / 0.951 m                       146 / 0.036 m (seed 0)
    //    2   101 / 0.893 m                       122 / 0.0338 m / 49.9 s (seed 1)
    //    3    66 / 1.04 m (a reset)              108 / 0.0351 m / 35.5 s (seed 1)
    //    4    50 / 0.94 m (a reset)               98 / 0.0353 m (seed 0)
    // 0.1 s gives gap 2 at 10 Hz and 3 at 20 Hz: about 30 % less CPU on MH05
    // for an ATE within the seeds' spread (room_loop: 0.0062 against
    // 0.0064 m).
    int minFramesBetweenKeyFrames = 3;
    // A keyframe when tracking keeps fewer than this share of the reference
    // keyframe's points (ORB-SLAM2's monocular thRefRatio). Measured, mean
    // of seeds 0-4: 0.75 gives MH05 74 instead of 107 keyframes, 2.4x less
    // CPU, ATE 0.0347 against 0.0328 m; KITTI-200 82 instead of 101, ATE
    // 0.901 against 0.989 m; but room_loop 0.0137 against 0.0063 m
    // (docs/determinism.md). slam-run / slam-bench --ref-ratio, slamd
    // daemon.ref_ratio.
    float refRatio = 0.9f;
    int minTrackedInliers = 30;
    int resetKeyFrames = 5;
    // After relocalising, no keyframe until this many frames confirmed the
    // pose. ORB-SLAM2 waits maxFramesBetweenKeyFrames (a second); a camera
    // moving on into new ground loses the map before that (measured on
    // room_short with 12 blanked frames: lost again 12 frames later).
    int relocConfirmFrames = 5;       // lost with this many keyframes or fewer: reset
    int localKeyFrameLimit = 80;
    // Frames seen while initialising are kept (features only, at most this
    // many, the most recent) and, backlogDelayFrames after the map was
    // initialised (when mapping has triangulated more points around the
    // initial pair), localised against the map's keyframes: chained outwards
    // from the initial reference frame, each one matched by projection of
    // the keyframes' points from its neighbour's estimate and refined by
    // pose-only optimisation. A frame enters the trajectory only with at
    // least minBacklogInliers inliers and a well-determined position: the
    // standard deviation of its camera centre along the worst direction
    // (from the inliers' information, 1 pixel noise) at most
    // maxBacklogCentreDeviation of the reference frame's median scene depth.
    // The first frame short of either ends the chain. 0 frames: the
    // trajectory starts at the initial pair, as ORB-SLAM2's does.
    // Measured on the EuRoC MH_05 segment (initialised at frame 63 from
    // frame 57, localised at frame 74, scene depth 0.93 map units): tracked
    // frames have 0.0001-0.0006; frames 56 back to 14 0.0004-0.0014 with
    // 40-60 mm ATE residuals; frame 13 0.0022: frames 0-13, the drone on
    // its take-off planks with only the far background in the map, had
    // 70-116 inliers but 0.1-0.36 m residuals when accepted.
    int initBacklogFrames = 100;
    int backlogDelayFrames = 10;
    int minBacklogInliers = 50;
    double maxBacklogCentreDeviation = 0.0015;
    uint64_t seed = 0;            // RANSAC seeds derive from it and the frame id
};

inline constexpr double kMappingBusySeconds = 0.1;

// The keyframe rates for a camera running at `fps`: at most a second between
// keyframes, and none while mapping counts as busy (mappingBusySeconds after
// the last one, at least the next frame).
void setCameraRate(TrackingParams& params, double fps, double mappingBusySeconds = kMappingBusySeconds);

struct TrackingResult {
    TrackingState state = TrackingState::NotInitialized;
    std::optional<SE3> Tcw;
    // Keyframes created by this frame, in the order local mapping must take them.
    std::vector<KeyFramePtr> newKeyFrames;
    bool mapReset = false;
    int inliers = 0;
};

class Tracking {
public:
    Tracking(Map& map, const PinholeCamera& camera, const ScaleLevels& levels, TrackingParams params);
    ~Tracking();

    TrackingResult track(std::unique_ptr<Frame> frame);

    TrackingState state() const { return state_; }
    // The map was loaded from a file: relocalise in it instead of initialising.
    void startInMap() { state_ = TrackingState::Lost; }
    // Localisation only (ORB-SLAM2's localisation mode): track and
    // relocalise in the map as it is, never creating a keyframe, so the map
    // neither grows nor changes its points' positions, and never resetting
    // it when lost. Takes effect from the next track().
    void setLocalisationOnly(bool on) { localisationOnly_ = on; }
    bool localisationOnly() const { return localisationOnly_; }
    // Relocalisation candidates from the vocabulary instead of the most
    // recent keyframes (borrowed; null: the bounded fallback search).
    void setPlaceRecognition(PlaceRecognition* places) { places_ = places; }
    // Keyframe poses moved under tracking (loop correction): the last frame
    // follows its reference keyframe so the motion model stays valid.
    void onMapCorrected();
    // Reference keyframe and relative pose of each tracked frame, so the
    // trajectory follows later map corrections.
    struct FrameRecord {
        uint64_t frameId;
        double timestamp;
        KeyFramePtr reference;
        SE3 Tcr;
    };
    const std::vector<FrameRecord>& records() const { return records_; }

private:
    bool initialise(TrackingResult& out);
    void createInitialMap(const std::vector<Eigen::Vector3d>& points, const std::vector<char>& triangulated,
                          const SE3& T21, TrackingResult& out);
    bool trackWithMotionModel();
    bool trackReferenceKeyFrame();
    bool trackLocalMap();
    bool relocalise();
    std::vector<KeyFramePtr> relocalisationCandidates();
    bool relocaliseAgainst(const KeyFramePtr& kf, std::vector<MapPointPtr> matches);
    void updateLocalMap();
    void searchLocalPoints();
    int optimizeCurrentPose();
    int optimizeFramePose(Frame& f) const;
    void keepForBacklog();
    void localiseBacklog();
    int localiseAgainst(Frame& f, const SE3& guess, const std::vector<KeyFramePtr>& kfs) const;
    bool needNewKeyFrame() const;
    KeyFramePtr createKeyFrame();
    void reset();

    Map& map_;
    const PinholeCamera& camera_;
    const ScaleLevels& levels_;
    TrackingParams params_;
    PlaceRecognition* places_ = nullptr;
    bool localisationOnly_ = false;

    TrackingState state_ = TrackingState::NotInitialized;
    std::unique_ptr<Frame> current_, last_, initial_;
    std::vector<int> initMatches_;
    std::vector<cv::Point2f> initPrevMatched_;
    std::optional<SE3> velocity_;
    KeyFramePtr referenceKf_, lastKf_;
    uint64_t lastKfFrameId_ = 0, lastRelocFrameId_ = 0;
    int matchesInliers_ = 0;
    std::vector<KeyFramePtr> localKeyFrames_;
    std::vector<MapPointPtr> localPoints_;
    std::vector<FrameRecord> records_;
    // Frames seen while initialising, in order; once initialised, localised
    // at frame backlogDue_ against the map around the initial pair.
    std::vector<std::unique_ptr<Frame>> backlog_;
    uint64_t backlogDue_ = 0;
    KeyFramePtr backlogIni_, backlogCur_;
};

}  // namespace slam
