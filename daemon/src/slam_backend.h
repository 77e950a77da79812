#pragma once
// The interface slamd drives. The real implementation runs the KPN SLAM
// pipeline (slam/ + kpn/); PassthroughBackend stands in for it in tests and
// for `slamd --backend=null`. Kept small on purpose: everything the daemon
// needs, nothing about how SLAM works inside.
//
// Thread-safety: implementations must be thread-safe. trySubmit() is called
// from the capture thread, saveMap() and writeTrajectory() also from the
// autosaver's (daemon/src/autosaver.h), everything else from the daemon's
// event loop.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frame.h"
#include "kpn/result.h"
#include "mapping.h"
#include "pose_feed.h"
#include "slam/geometry/se3.h"

namespace slamd {

struct ChannelStats {
    std::string name;
    uint64_t tokens = 0;
    uint64_t fill = 0;
    uint64_t highWater = 0;
    uint64_t capacity = 0;
    double writerBlockedS = 0.0;
    double readerBlockedS = 0.0;
};

struct ProcessWait {
    std::string what;      // e.g. "adjustments"
    std::string producer;  // process or group waited for
    double blockedS = 0.0;  // part of the process's blockedS
};

struct ProcessStats {
    std::string name;
    int replica = 0;
    std::vector<int> cpus;  // affinity as read back from the kernel
    double busyS = 0.0;
    double blockedS = 0.0;
    // Waits outside the channels (tracking for an adjustment in shared memory).
    std::vector<ProcessWait> waits;
    // Serial work (topology key serial_on): scopes run, and how many of them
    // on the first replica's cores (kpn::ProcessStats).
    std::uint64_t serialScopes = 0;
    std::uint64_t serialMoved = 0;
    // Worker threads of the process (kpn::Process::Worker: LC's global
    // adjustments): how many run now, and their running time so far.
    int workers = 0;
    double workerS = 0.0;
};

// The monitor's verdict (kpn/report.h) over the last seconds of the
// network's run.
struct Bottleneck {
    std::string name;     // process or replicated group
    std::string process;  // its busiest replica
    double busyShare = 0.0;
    bool fifoEvidence = false;
    bool inputBound = false;  // the network keeps up with its camera
    std::string reason;
    double windowS = 0.0;  // the stretch of the run judged, ending now
};

// How much of the recent run the live verdict covers: between half this and
// all of it.
inline constexpr std::chrono::seconds kBottleneckWindow{10};

struct BackendStats {
    uint64_t framesSubmitted = 0;  // accepted by trySubmit
    uint64_t framesProcessed = 0;  // left the pipeline
    std::string trackingState;     // e.g. "ok", "lost", "not-initialized"; "no-slam" for passthrough
    double fps = 0.0;              // processed frames per second, recent window
    double latencyS = 0.0;         // submit -> result, recent mean
    std::optional<PoseEvent> pose;     // the last frame tracking placed (Twc set; may be older than the last processed)
    std::optional<uint64_t> lastFrameId;  // the last processed frame's index
    std::string mapping;               // mapping currently running
    std::vector<ChannelStats> channels;
    std::vector<ProcessStats> processes;
    std::optional<Bottleneck> bottleneck;  // none without a running network
    // The map's size after the last processed frame (none without SLAM).
    std::optional<uint64_t> mapKeyFrames, mapPoints;
    // The map file the run started in and its size then (empty path: the
    // run began with an empty map).
    std::string mapLoadedFrom;
    uint64_t mapLoadedKeyFrames = 0, mapLoadedPoints = 0;
    // Localisation only (true) or building the map (false); none without SLAM.
    std::optional<bool> localisationOnly;
    // At its bound (mapMaxKeyFrames, 0: none) for the last processed frame:
    // not extended any more.
    bool mapFull = false;
    uint64_t mapMaxKeyFrames = 0;
    // slam::SlamSystem::mapRevision(): moves when the map's content changes
    // (none without SLAM: its map file is always written).
    std::optional<uint64_t> mapRevision;
};

class SlamBackend {
public:
    virtual ~SlamBackend() = default;

    // Short identifier, reported in status ("passthrough", "kpn-slam").
    virtual std::string name() const = 0;

    // Builds and starts the network for this mapping. Called once.
    virtual kpn::Status start(const Mapping& mapping) = 0;

    // Non-blocking: true when the frame was taken, false when the pipeline's
    // input is full. The daemon decides what to do with a refused frame
    // (live cameras keep only the newest, replay retries).
    virtual bool trySubmit(const Frame& frame) = 0;

    virtual BackendStats stats() const = 0;

    // Where to push every processed frame's outcome, in frame order, from
    // the backend's own thread (nullptr: nowhere). Borrowed; set before
    // start(). A backend without poses (passthrough) pushes nothing.
    virtual void setPoseFeed(PoseFeed* feed) { (void)feed; }

    // Re-pins the live threads of a mapping with the same topology and
    // replication counts. No frame is lost.
    virtual kpn::Status setAffinity(const Mapping& mapping) = 0;

    // Switches to a mapping with different replication counts, keeping the
    // map and every frame already accepted.
    virtual kpn::Status reconfigure(const Mapping& mapping) = 0;

    // Localisation only: track in the map without extending it (no
    // keyframes, no mapping), from the next frame on; false builds it again.
    // Refused while the map is empty, and by a backend without a map.
    virtual kpn::Status setLocalisationOnly(bool on) {
        (void)on;
        return kpn::Error("the " + name() + " backend keeps no map");
    }

    virtual kpn::Status saveMap(const std::string& path) = 0;
    virtual kpn::Status writeTrajectory(const std::string& path) = 0;

    // Processes every accepted frame, then stops all threads. Idempotent.
    virtual kpn::Status drainAndStop() = 0;
};

}  // namespace slamd
