#include "kpn_slam_backend.h"

#include <numeric>

#include "kpn/log.h"
#include "kpn/report.h"
#include "slam/io/tum_trajectory.h"

namespace slamd {

// One-slot input of the network (a live camera keeps only the newest frame;
// the daemon decides what to do with a refused one). Ends the stream on close().
// One Inbox serves every network of the backend's life: the capture thread
// calls tryPut() while the event loop swaps networks (reconfigure), so the
// object itself must never be replaced; open() starts the next stream.
// Closed until the first network is launched.
class KpnSlamBackend::Inbox final : public slam::FrameSource {
public:
    void open() {
        std::lock_guard lock(mutex_);
        closed_ = false;
    }
    bool tryPut(slam::SourceFrame f) {
        std::lock_guard lock(mutex_);
        if (closed_ || slot_) return false;
        slot_ = std::move(f);
        cv_.notify_all();
        return true;
    }
    void awaitNext() override {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return slot_ || closed_; });
    }
    std::optional<kpn::Result<slam::SourceFrame>> next() override {
        awaitNext();
        // LoadImages is the only taker: a frame seen by awaitNext() stays.
        std::lock_guard lock(mutex_);
        if (!slot_) return std::nullopt;
        slam::SourceFrame f = std::move(*slot_);
        slot_.reset();
        return kpn::Result<slam::SourceFrame>(std::move(f));
    }
    void close() {
        std::lock_guard lock(mutex_);
        closed_ = true;
        cv_.notify_all();
    }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    std::optional<slam::SourceFrame> slot_;
    bool closed_ = true;
};

KpnSlamBackend::KpnSlamBackend(const slam::PinholeCamera& camera, slam::SlamConfig config,
                               std::shared_ptr<const slam::Vocabulary> vocabulary)
    : camera_(camera), system_(camera_, config, std::move(vocabulary)), inbox_(std::make_unique<Inbox>()) {}

KpnSlamBackend::~KpnSlamBackend() { (void)stopNetwork(); }

kpn::Result<kpn::Topology> KpnSlamBackend::topologyFor(const Mapping& mapping) const {
    if (mapping.source.empty()) return kpn::Error("mapping '" + mapping.name + "' has no topology file");
    auto topo = slam::loadSlamTopology(mapping.source);
    if (!topo) return topo.error();
    // The daemon's pins (possibly folded onto this machine) decide the cores.
    for (auto& p : topo->processes) {
        std::vector<std::vector<int>> cores(static_cast<size_t>(p.replicas));
        bool any = false;
        for (const auto& pin : mapping.pins)
            if (pin.process == p.name && pin.replica >= 0 && pin.replica < p.replicas) {
                cores[static_cast<size_t>(pin.replica)] = pin.cpus;
                any = true;
            }
        if (any) p.cores = cores;
    }
    topo->policy = kpn::CorePolicy::Strict;
    // Check the cores here, before a network is started or stopped: the
    // network checks them only when its thread starts the graph, and an
    // error there would leave a backend that accepts frames but has no
    // pipeline (start() succeeding on a 2-core machine with an 8-core
    // mapping, reconfigure() stopping a good network for a bad one).
    auto cpus = kpn::CpuInfo::current();
    if (!cpus) return cpus.error();
    for (const auto& [process, cores] : topo->mapping())
        if (auto r = kpn::resolveCores(process, cores, *cpus, kpn::CorePolicy::Strict); !r)
            return kpn::Error(r.error()).context("mapping '" + mapping.name + "'");
    return topo;
}

kpn::Status KpnSlamBackend::launch(const Mapping& mapping) {
    auto topo = topologyFor(mapping);
    if (!topo) return topo.error();
    network_ = std::make_unique<slam::SlamNetwork>(system_, *topo);
    {
        std::lock_guard lock(mutex_);
        recent_.reset();
        mapping_ = mapping.name;
        lastError_ = {};
    }
    // Open before LoadImages first looks: a closed inbox ends its stream at once.
    inbox_->open();
    runner_ = std::thread([this] {
        kpn::Status s = network_->run(*inbox_, [this](const slam::FrameOutcome& o) { onFrame(o); });
        if (!s) KPN_LOG_ERROR("backend") << "SLAM network stopped: " << s.error().message;
        std::lock_guard lock(mutex_);
        lastError_ = s;
    });
    return {};
}

kpn::Status KpnSlamBackend::loadMap(const std::string& path) {
    if (started_) return kpn::Error(path + ": a map can only be loaded before the SLAM backend starts");
    if (auto s = system_.loadMap(path); !s) return s;
    // No network runs yet: the map is ours to count.
    std::lock_guard lock(mutex_);
    loadedFrom_ = path;
    loadedKeyFrames_ = system_.map().numKeyFrames();
    loadedPoints_ = system_.map().numMapPoints();
    mapKeyFrames_ = loadedKeyFrames_;
    mapPoints_ = loadedPoints_;
    KPN_LOG_INFO("backend") << "loaded " << path << ": " << loadedKeyFrames_ << " keyframes, " << loadedPoints_
                            << " map points; tracking relocalises in it";
    return {};
}

kpn::Status KpnSlamBackend::start(const Mapping& mapping) {
    if (started_) return kpn::Error("the SLAM backend is already started");
    if (auto s = launch(mapping); !s) return s;
    started_ = true;
    return {};
}

bool KpnSlamBackend::trySubmit(const Frame& frame) {
    uint64_t index;
    {
        std::lock_guard lock(mutex_);
        index = nextIndex_;
    }
    if (!inbox_->tryPut({index, frame.timestamp, frame.gray})) return false;
    std::lock_guard lock(mutex_);
    ++nextIndex_;
    ++submitted_;
    inFlight_.push_back({index, frame.timestamp, std::chrono::steady_clock::now()});
    return true;
}

void KpnSlamBackend::onFrame(const slam::FrameOutcome& o) {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    ++processed_;
    state_ = slam::toString(o.state);
    lastFrameId_ = o.frameId;
    mapKeyFrames_ = o.mapKeyFrames;
    mapPoints_ = o.mapPoints;
    mapFull_ = o.mapFull;
    // Before this frame's pose: a reset, loop or merge moved the map it is in.
    if (o.mapReset || !o.loops.empty() || o.globalBa) ++resetCounter_;
    double timestamp = 0.0;
    while (!inFlight_.empty() && inFlight_.front().index <= o.frameId) {
        if (inFlight_.front().index == o.frameId) {
            timestamp = inFlight_.front().timestamp;
            recentLatency_.push_back(std::chrono::duration<double>(now - inFlight_.front().submitted).count());
            if (recentLatency_.size() > 50) recentLatency_.pop_front();
        }
        inFlight_.pop_front();
    }
    PoseEvent event{o.frameId, timestamp, state_, std::nullopt, resetCounter_};
    if (o.Tcw) {
        event.Twc = o.Tcw->inverse();
        pose_ = event;
    }
    if (feed_) feed_->push(std::move(event));
    recentDone_.push_back(now);
    while (recentDone_.size() > 2 && now - recentDone_.front() > std::chrono::seconds(5)) recentDone_.pop_front();
}

BackendStats KpnSlamBackend::stats() const {
    BackendStats s;
    kpn::GraphSnapshot snap;
    {
        std::lock_guard lock(mutex_);
        s.framesSubmitted = submitted_;
        s.framesProcessed = processed_;
        s.trackingState = lastError_ ? state_ : "failed: " + lastError_.error().message;
        s.pose = pose_;
        s.lastFrameId = lastFrameId_;
        s.mapping = mapping_;
        s.mapKeyFrames = mapKeyFrames_;
        s.mapPoints = mapPoints_;
        s.mapLoadedFrom = loadedFrom_;
        s.mapLoadedKeyFrames = loadedKeyFrames_;
        s.mapLoadedPoints = loadedPoints_;
        s.localisationOnly = system_.localisationOnly();
        s.mapFull = mapFull_;
        s.mapMaxKeyFrames = system_.config().maxKeyFrames;
        s.mapRevision = system_.mapRevision();
        if (recentDone_.size() >= 2) {
            const double span = std::chrono::duration<double>(recentDone_.back() - recentDone_.front()).count();
            if (span > 0) s.fps = static_cast<double>(recentDone_.size() - 1) / span;
        }
        if (!recentLatency_.empty())
            s.latencyS = std::accumulate(recentLatency_.begin(), recentLatency_.end(), 0.0) /
                         static_cast<double>(recentLatency_.size());
    }
    if (network_) snap = network_->snapshot();
    for (const auto& c : snap.channels)
        s.channels.push_back({c.name, c.tokens, c.fill, c.highWater, c.capacity, 1e-9 * static_cast<double>(c.writerBlockedNs),
                              1e-9 * static_cast<double>(c.readerBlockedNs)});
    for (const auto& p : snap.processes) {
        const auto hash = p.name.find('#');
        int replica = 0;
        if (hash != std::string::npos && std::isdigit(static_cast<unsigned char>(p.name[hash + 1])))
            replica = std::atoi(p.name.c_str() + hash + 1);
        // What the kernel reports while the thread runs, else the mapping asked.
        ProcessStats ps{p.name, replica, p.affinity.empty() ? p.cores : p.affinity,
                        1e-9 * static_cast<double>(p.busyNs), 1e-9 * static_cast<double>(p.blockedNs), {}};
        for (const auto& w : p.waits) ps.waits.push_back({w.what, w.producer, 1e-9 * static_cast<double>(w.blockedNs)});
        ps.serialScopes = p.serialScopes;
        ps.serialMoved = p.serialMoved;
        ps.workers = p.workers;
        ps.workerS = 1e-9 * static_cast<double>(p.workerNs);
        s.processes.push_back(std::move(ps));
    }
    if (!snap.processes.empty() && snap.elapsedNs > 0) {
        kpn::GraphSnapshot window;
        {
            std::lock_guard lock(mutex_);
            window = recent_.update(snap);
        }
        const kpn::Report r = kpn::makeReport(window);
        s.bottleneck = Bottleneck{r.bottleneck,  r.bottleneckProcess, r.bottleneckBusyShare,
                                  r.fifoEvidence, r.inputBound,        r.reason,
                                  1e-9 * static_cast<double>(window.elapsedNs)};
    }
    return s;
}

kpn::Status KpnSlamBackend::setAffinity(const Mapping& mapping) {
    if (!network_) return kpn::Error("the SLAM backend is not running");
    {
        // A network that stopped takes a new mapping silently (as the one
        // for its next run); say that nothing runs instead.
        std::lock_guard lock(mutex_);
        if (!lastError_) return kpn::Error(lastError_.error()).context("the SLAM network is not running");
    }
    auto topo = topologyFor(mapping);
    if (!topo) return topo.error();
    if (auto s = network_->setMapping(topo->mapping(), kpn::CorePolicy::Strict); !s) return s;
    std::lock_guard lock(mutex_);
    mapping_ = mapping.name;
    return {};
}

kpn::Status KpnSlamBackend::stopNetwork() {
    inbox_->close();
    if (runner_.joinable()) runner_.join();
    std::lock_guard lock(mutex_);
    return lastError_;
}

kpn::Status KpnSlamBackend::reconfigure(const Mapping& mapping) {
    auto topo = topologyFor(mapping);
    if (!topo) return topo.error();
    // Drain: every accepted frame is tracked and every adjustment applied,
    // then the new network continues on the same map.
    if (auto s = stopNetwork(); !s) return s;
    return launch(mapping);
}

kpn::Status KpnSlamBackend::saveMap(const std::string& path) { return system_.saveMap(path); }

kpn::Status KpnSlamBackend::writeTrajectory(const std::string& path) {
    return slam::writeTumTrajectory(path, system_.trajectory());
}

kpn::Status KpnSlamBackend::drainAndStop() { return stopNetwork(); }

}  // namespace slamd
