#pragma once
// The SLAM stages composed in their defined order: features() is the
// order-independent per-frame part (thread-safe, callable for several frames
// at once); processFrame() is the sequential part — tracking of the frame,
// then local mapping of each keyframe it created — and must be called in
// frame order from one thread at a time. The KPN network (pipeline/) runs
// exactly these two parts on its processes, which is why its output equals a
// sequential run bit for bit.

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/camera/pinhole_camera.h"
#include "slam/data/frame.h"
#include "slam/data/map.h"
#include "slam/feature/orb_extractor.h"
#include "slam/feature/orb_params.h"
#include "slam/io/trajectory.h"
#include "slam/module/global_bundle_adjustment.h"
#include "slam/module/local_mapping.h"
#include "slam/module/loop_closing.h"
#include "slam/module/place_recognition.h"
#include "slam/module/tracking.h"

namespace slam {

struct SlamConfig {
    OrbParams orb;
    // Frames between building a local bundle adjustment and applying its
    // result: the window in which mapping replicas solve it while tracking
    // goes on. Part of the result's definition (same lag, same output).
    int baLagFrames = 2;
    // Features for the two initialisation frames (ORB-SLAM2 doubles them).
    int initFeatureFactor = 2;
    TrackingParams tracking;
    LocalMappingParams mapping;
    // Used when the system has a vocabulary.
    LoopClosingParams loop;
    // After each loop correction; solved off the tracking path (the
    // network's LoopClosing process) and applied globalBaLagFrames frames
    // after the loop's frame, or later for a larger map: when a camera at
    // its rate has given the frames a solver needs for the job at
    // globalBaObservationsPerSecond (globalBaLagFrames()). Tracking waits
    // for an adjustment not solved when due, so a fixed lag stalled the pose
    // stream after a loop in a large map or on a slow board. Part of the
    // result's definition like baLagFrames. The rate budgets a Cortex-A15 at
    // 1.8 GHz (the XU4's big core LC runs on in map3) as roughly ten times
    // slower per core than this project's x86 development host (stock
    // ORB-SLAM2: 4.9 fps on the XU4 in the paper, 42-55 fps on the MH05
    // segment here; not measured on a board): measured here, sequentially,
    // room_loop's adjustment of 59 727 observations took 0.70-0.72 s, about
    // 12 us each, so about 8000 per second on the board. room_loop's is due
    // 150 frames after its loop instead of 20.
    GlobalBaParams globalBa;
    int globalBaLagFrames = 20;
    double globalBaObservationsPerSecond = 8000;
    // A bound on the map (0: none): a frame that finds this many keyframes
    // in the map creates none, as in localisation only. Keyframes are culled
    // only when a new one is mapped, so a map at its bound stays there: from
    // then on tracking goes on in it without extending it. Deterministic (it
    // depends on the map alone), and what keeps a long flight over new
    // ground within a board's memory (docs/daemon.md).
    size_t maxKeyFrames = 0;
};

// Where the results of local bundle adjustments come from: solved inline by
// the sequential baseline, or by LocalMapping replicas in the KPN network.
class BaResultSource {
public:
    virtual ~BaResultSource() = default;
    // Blocks until the job's solution exists; an error ends the run.
    virtual kpn::Result<BaSolution> await(const BaJob& job) = 0;
};

// Solves each job on the calling thread when it is due.
class InlineBaSolver final : public BaResultSource {
public:
    kpn::Result<BaSolution> await(const BaJob& job) override { return solveBaJob(job); }
};

struct FrameOutcome {
    uint64_t frameId = 0;
    TrackingState state = TrackingState::NotInitialized;
    std::optional<SE3> Tcw;
    int newKeyFrames = 0;
    int inliers = 0;
    bool mapReset = false;
    // Loops closed at this frame's keyframes.
    std::vector<LoopReport> loops;
    // Adjustments created by this frame's keyframes, to hand to a solver
    // (global ones after a loop among them).
    std::vector<std::shared_ptr<const BaJob>> baJobs;
    // A global adjustment merged into the map before this frame was tracked.
    std::optional<GlobalBaMerge> globalBa;
    // The map's size once this frame's keyframes were mapped (keyframes
    // culled but not yet purged included): for monitoring, without a lock.
    size_t mapKeyFrames = 0, mapPoints = 0;
    // The map was at SlamConfig::maxKeyFrames for this frame: not extended.
    bool mapFull = false;
};

class SlamSystem {
public:
    // Without a vocabulary there is no loop closing, and relocalisation
    // searches only the most recent keyframes.
    SlamSystem(const PinholeCamera& camera, SlamConfig config,
               std::shared_ptr<const Vocabulary> vocabulary = nullptr);
    ~SlamSystem();
    SlamSystem(const SlamSystem&) = delete;
    SlamSystem& operator=(const SlamSystem&) = delete;

    const SlamConfig& config() const { return config_; }

    // Order-independent part: ORB extraction and undistortion. Thread-safe.
    // (While initialising, the sequential part re-extracts the frame with
    // more features itself, so this part never depends on tracking state.)
    FrameFeatures features(const cv::Mat& gray) const;

    // Sequential part, in frame order: applies the adjustments due by this
    // frame (awaiting them from `results`), tracks, maps new keyframes.
    kpn::Result<FrameOutcome> processFrame(uint64_t frameId, double timestamp, FrameFeatures features,
                                           BaResultSource& results);
    // Convenience for single-threaded use: solves adjustments inline.
    FrameOutcome processFrame(uint64_t frameId, double timestamp, FrameFeatures features);
    // Applies every adjustment still pending (end of the sequence).
    kpn::Status finish(BaResultSource& results);
    kpn::Status finish();

    // Every tracked frame's pose through its reference keyframe, so later map
    // corrections (bundle adjustment, loop closing) are reflected.
    // trajectory(), keyFrameTrajectory() and saveMap() may be called from any
    // thread while a network runs: they wait for the frame in progress, and
    // the frames after it wait for them (saveMap: only while it encodes the
    // map, not while the file is written).
    Trajectory trajectory() const;
    Trajectory keyFrameTrajectory() const;
    kpn::Status saveMap(const std::string& path) const;
    // Loads a map to track in (relocalising first). Only before the first frame.
    kpn::Status loadMap(const std::string& path);
    // Localisation only (Tracking::setLocalisationOnly): no keyframe is
    // created, so mapping and loop closing idle and the map stays as it is;
    // adjustments already in flight still land. Any thread, without waiting
    // for the frame in progress: applies from the next frame processed. An
    // error while the map is empty (nothing to localise in); a map reset
    // before the next frame cancels the request (logged). Off again: mapping
    // resumes at the next keyframe decision.
    kpn::Status setLocalisationOnly(bool on);
    bool localisationOnly() const { return localisationOnly_.load(); }

    const Map& map() const { return map_; }
    TrackingState state() const { return tracking_.state(); }
    int loopsClosed() const { return loop_ ? loop_->loopsClosed() : 0; }
    // Global adjustments merged into the map (a later loop drops one still
    // in flight, as ORB-SLAM2 aborts it).
    int globalAdjustments() const { return globalAdjustments_; }
    // Goes up whenever the map's content changes: a keyframe made, an
    // adjustment or loop correction applied, a reset. Not for the
    // visibility counters tracking keeps on points, which every frame moves.
    // A saver compares it with the value at its last save (slamd's autosave
    // skips rewriting an unchanged map). Any thread.
    uint64_t mapRevision() const { return mapRevision_.load(); }
    // Seconds spent so far in each stage of the sequential part (steady
    // clock on the calling thread; on one core that is its CPU time).
    // Adjustments solved elsewhere are not in here.
    struct StageSeconds {
        double tracking = 0, mapping = 0, loopClosing = 0;
        uint64_t keyFrames = 0;  // created by tracking
    };
    StageSeconds stageSeconds() const;
    bool hasVocabulary() const { return vocabulary_ != nullptr; }
    const ScaleLevels& levels() const { return levels_; }
    const PinholeCamera& camera() const { return camera_; }

private:
    PinholeCamera camera_;
    SlamConfig config_;
    ScaleLevels levels_;
    FrameFeatures extract(const cv::Mat& gray, const OrbExtractor& extractor) const;

    OrbExtractor extractor_, initExtractor_;
    Map map_;
    std::shared_ptr<const Vocabulary> vocabulary_;
    std::unique_ptr<PlaceRecognition> places_;
    Tracking tracking_;
    LocalMapping mapping_;
    std::unique_ptr<LoopClosing> loop_;
    struct Pending {
        std::shared_ptr<const BaJob> job;
        // False once a loop correction moved the map under the job's copy:
        // it is still awaited (its solver must not be left hanging) but its
        // result is dropped.
        bool apply = true;
    };
    std::deque<Pending> pending_;  // by due frame, then creation
    int globalAdjustments_ = 0;
    void addPending(std::shared_ptr<const BaJob> job);
    StageSeconds stages_;
    InlineBaSolver inline_;

    // Applies the adjustments due by frameId; reports a merged global one.
    kpn::Status applyDue(uint64_t frameId, BaResultSource& results, std::optional<GlobalBaMerge>* global = nullptr);

    // Held by the sequential part for each frame, and by readers from other
    // threads; frame order itself comes from the network's ring.
    mutable std::mutex stateMutex_;
    std::atomic<bool> localisationOnly_{false};
    bool mapFull_ = false;  // at maxKeyFrames for the last frame
    std::atomic<size_t> keyFramesAfterFrame_{0};
    std::atomic<uint64_t> mapRevision_{0};  // the map's, after the last frame (or load)
};

}  // namespace slam
