#pragma once
// The real backend: the KPN SLAM network of slam/ (LI -> T replicas -> LM
// replicas -> LC) fed by the daemon's frames. The SLAM state (map,
// trajectory) lives in one slam::SlamSystem that outlives the networks, so a
// profile switch with another replication count drains the running network
// and starts the new one on the same map: no accepted frame and no map point
// is lost. Thread-safe (see SlamBackend).

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "kpn/graph_snapshot.h"
#include "kpn/topology.h"
#include "slam/pipeline/slam_network.h"
#include "slam/pipeline/slam_system.h"
#include "slam_backend.h"

namespace slamd {

class KpnSlamBackend final : public SlamBackend {
public:
    // `vocabulary`: relocalisation and loop closing (null: without).
    KpnSlamBackend(const slam::PinholeCamera& camera, slam::SlamConfig config,
                   std::shared_ptr<const slam::Vocabulary> vocabulary = nullptr);
    ~KpnSlamBackend() override;
    KpnSlamBackend(const KpnSlamBackend&) = delete;
    KpnSlamBackend& operator=(const KpnSlamBackend&) = delete;

    // Before start(): continue in the map saved in `path` instead of an
    // empty one (slam::loadMap checks calibration, vocabulary and content);
    // tracking then relocalises in it. Nothing is loaded on an error.
    kpn::Status loadMap(const std::string& path);

    std::string name() const override { return "kpn-slam"; }
    kpn::Status start(const Mapping& mapping) override;
    bool trySubmit(const Frame& frame) override;
    BackendStats stats() const override;
    void setPoseFeed(PoseFeed* feed) override { feed_ = feed; }
    kpn::Status setAffinity(const Mapping& mapping) override;
    kpn::Status reconfigure(const Mapping& mapping) override;
    kpn::Status setLocalisationOnly(bool on) override { return system_.setLocalisationOnly(on); }
    kpn::Status saveMap(const std::string& path) override;
    kpn::Status writeTrajectory(const std::string& path) override;
    kpn::Status drainAndStop() override;

private:
    class Inbox;
    kpn::Result<kpn::Topology> topologyFor(const Mapping& mapping) const;
    kpn::Status launch(const Mapping& mapping);
    kpn::Status stopNetwork();
    void onFrame(const slam::FrameOutcome& outcome);

    slam::PinholeCamera camera_;
    slam::SlamSystem system_;
    std::unique_ptr<Inbox> inbox_;
    std::unique_ptr<slam::SlamNetwork> network_;
    std::thread runner_;

    mutable std::mutex mutex_;
    kpn::Status lastError_;
    std::string mapping_;
    std::string loadedFrom_;  // the map file loadMap() loaded, and its size then
    uint64_t loadedKeyFrames_ = 0, loadedPoints_ = 0;
    uint64_t mapKeyFrames_ = 0, mapPoints_ = 0;  // after the last processed frame
    bool mapFull_ = false;
    bool started_ = false;
    uint64_t submitted_ = 0, processed_ = 0, nextIndex_ = 0;
    std::string state_ = "not-initialized";
    std::optional<PoseEvent> pose_;
    std::optional<uint64_t> lastFrameId_;
    PoseFeed* feed_ = nullptr;
    uint32_t resetCounter_ = 0;
    struct InFlight {
        uint64_t index;
        double timestamp;  // capture time
        std::chrono::steady_clock::time_point submitted;
    };
    std::deque<InFlight> inFlight_;
    std::deque<std::chrono::steady_clock::time_point> recentDone_;
    std::deque<double> recentLatency_;
    // The live bottleneck is judged over the last kBottleneckWindow/2 to
    // kBottleneckWindow of the network's run; restarted for every network.
    mutable kpn::SnapshotWindow recent_{static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(kBottleneckWindow).count())};
};

}  // namespace slamd
