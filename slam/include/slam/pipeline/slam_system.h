#pragma once
// The SLAM stages composed in their defined order: features() is the
// order-independent per-frame part (thread-safe, callable for several frames
// at once); processFrame() is the sequential part — tracking of the frame,
// then local mapping of each keyframe it created — and must be called in
// frame order from one thread at a time. The KPN network (pipeline/) runs
// exactly these two parts on its processes, which is why its output equals a
// sequential run bit for bit.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/camera/pinhole_camera.h"
#include "slam/data/frame.h"
#include "slam/data/map.h"
#include "slam/feature/orb_extractor.h"
#include "slam/feature/orb_params.h"
#include "slam/io/trajectory.h"
#include "slam/module/local_mapping.h"
#include "slam/module/tracking.h"

namespace slam {

struct SlamConfig {
    OrbParams orb;
    // Features for the two initialisation frames (ORB-SLAM2 doubles them).
    int initFeatureFactor = 2;
    TrackingParams tracking;
    LocalMappingParams mapping;
};

struct FrameOutcome {
    uint64_t frameId = 0;
    TrackingState state = TrackingState::NotInitialized;
    std::optional<SE3> Tcw;
    int newKeyFrames = 0;
    int inliers = 0;
    bool mapReset = false;
};

class SlamSystem {
public:
    SlamSystem(const PinholeCamera& camera, SlamConfig config);
    ~SlamSystem();
    SlamSystem(const SlamSystem&) = delete;
    SlamSystem& operator=(const SlamSystem&) = delete;

    // Order-independent part: ORB extraction and undistortion. Thread-safe.
    FrameFeatures features(const cv::Mat& gray, bool initialising) const;
    // Whether the next frame would be used for initialisation (more features).
    bool initialising() const { return tracking_.state() == TrackingState::NotInitialized; }

    // Sequential part, in frame order.
    FrameOutcome processFrame(uint64_t frameId, double timestamp, FrameFeatures features);

    // Every tracked frame's pose through its reference keyframe, so later map
    // corrections (bundle adjustment, loop closing) are reflected.
    Trajectory trajectory() const;
    Trajectory keyFrameTrajectory() const;

    const Map& map() const { return map_; }
    TrackingState state() const { return tracking_.state(); }
    const ScaleLevels& levels() const { return levels_; }
    const PinholeCamera& camera() const { return camera_; }

private:
    PinholeCamera camera_;
    SlamConfig config_;
    ScaleLevels levels_;
    OrbExtractor extractor_, initExtractor_;
    Map map_;
    Tracking tracking_;
    LocalMapping mapping_;
};

// The pose of a keyframe, following the spanning tree for culled ones.
SE3 keyFramePose(const KeyFrame& kf);

}  // namespace slam
