#include "slam/pipeline/slam_system.h"

#include <algorithm>
#include <chrono>

#include <opencv2/core/utility.hpp>

#include "kpn/log.h"
#include "slam/data/durable_file.h"
#include "slam/data/map_file.h"

namespace slam {

namespace {
OrbParams initParams(const SlamConfig& c) {
    OrbParams p = c.orb;
    p.nFeatures *= c.initFeatureFactor;
    return p;
}
}  // namespace

SlamSystem::SlamSystem(const PinholeCamera& camera, SlamConfig config, std::shared_ptr<const Vocabulary> vocabulary)
    : camera_(camera),
      config_(config),
      levels_(ScaleLevels::fromParams(config.orb)),
      extractor_(config.orb),
      initExtractor_(initParams(config)),
      vocabulary_(std::move(vocabulary)),
      tracking_(map_, camera_, levels_, config.tracking),
      mapping_(map_, levels_, config.mapping) {
    // Parallelism comes from the network's pinned processes. OpenCV's own
    // worker pool would start threads that inherit whichever process's
    // affinity spawned them and are never re-pinned by a profile switch (seen
    // in the daemon's end-to-end test), and would make the one-core
    // sequential baseline use several.
    cv::setNumThreads(0);
    if (vocabulary_) {
        places_ = std::make_unique<PlaceRecognition>(map_, *vocabulary_);
        tracking_.setPlaceRecognition(places_.get());
        mapping_.setPlaceRecognition(places_.get());
        LoopClosingParams lp = config.loop;
        lp.seed ^= config.tracking.seed;
        loop_ = std::make_unique<LoopClosing>(map_, *places_, levels_, lp);
    }
}

SlamSystem::~SlamSystem() = default;

FrameFeatures SlamSystem::features(const cv::Mat& gray) const { return extract(gray, extractor_); }

FrameFeatures SlamSystem::extract(const cv::Mat& gray, const OrbExtractor& extractor) const {
    FrameFeatures f;
    f.image = gray;
    extractor.extract(gray, f.keys, f.descriptors);
    std::vector<cv::Point2f> pts;
    pts.reserve(f.keys.size());
    for (const auto& kp : f.keys) pts.push_back(kp.pt);
    const auto un = camera_.undistortPoints(pts);
    f.keysUn = f.keys;
    for (size_t i = 0; i < un.size(); ++i) f.keysUn[i].pt = un[i];
    return f;
}

void SlamSystem::addPending(std::shared_ptr<const BaJob> job) {
    // Global adjustments are due later than the local ones created after
    // them; those must not wait behind it.
    auto at = std::upper_bound(pending_.begin(), pending_.end(), job->applyAtFrame,
                               [](uint64_t due, const Pending& p) { return due < p.job->applyAtFrame; });
    pending_.insert(at, {std::move(job), true});
}

kpn::Status SlamSystem::applyDue(uint64_t frameId, BaResultSource& results, std::optional<GlobalBaMerge>* global) {
    while (!pending_.empty() && pending_.front().job->applyAtFrame <= frameId) {
        auto [job, apply] = pending_.front();
        auto sol = results.await(*job);
        if (!sol) return sol.error();
        pending_.pop_front();
        if (!apply) continue;
        ++mapRevision_;
        if (!job->global) {
            mapping_.apply(*job, *sol);
            continue;
        }
        const GlobalBaMerge merge = applyGlobalBa(map_, levels_, *job, *sol);
        ++globalAdjustments_;
        // Local adjustments still pending were copied from the map before
        // this merge: applying them would undo part of it.
        for (auto& p : pending_) p.apply = false;
        tracking_.onMapCorrected();
        if (global) *global = merge;
    }
    return {};
}

kpn::Result<FrameOutcome> SlamSystem::processFrame(uint64_t frameId, double timestamp, FrameFeatures features,
                                                   BaResultSource& results) {
    std::lock_guard lock(stateMutex_);
    std::optional<GlobalBaMerge> merged;
    if (auto s = applyDue(frameId, results, &merged); !s) return s.error();
    bool localise = localisationOnly_.load();
    if (localise && map_.numKeyFrames() == 0) {
        localisationOnly_.store(false);
        localise = false;
        KPN_LOG_WARN("slam") << "frame " << frameId << ": localisation only cancelled: the map was reset";
    }
    const bool full = config_.maxKeyFrames > 0 && map_.numKeyFrames() >= config_.maxKeyFrames;
    if (full && !mapFull_)
        KPN_LOG_WARN("slam") << "frame " << frameId << ": the map holds " << map_.numKeyFrames()
                             << " keyframes, its bound: it is not extended any more, tracking goes on in it";
    mapFull_ = full;
    tracking_.setLocalisationOnly(localise || full);
    if (tracking_.state() == TrackingState::NotInitialized && config_.initFeatureFactor > 1 && !features.image.empty())
        features = extract(features.image, initExtractor_);
    auto frame = std::make_unique<Frame>(frameId, timestamp, camera_, levels_, std::move(features));
    using Clock = std::chrono::steady_clock;
    auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    const auto t0 = Clock::now();
    TrackingResult r = tracking_.track(std::move(frame));
    stages_.tracking += since(t0);
    stages_.keyFrames += r.newKeyFrames.size();
    if (!r.newKeyFrames.empty() || r.mapReset) ++mapRevision_;
    FrameOutcome out;
    out.frameId = frameId;
    out.mapFull = full;
    out.globalBa = merged;
    out.state = r.state;
    out.Tcw = r.Tcw;
    out.inliers = r.inliers;
    out.mapReset = r.mapReset;
    out.newKeyFrames = static_cast<int>(r.newKeyFrames.size());
    if (r.mapReset) {
        // Adjustments in flight belong to the map just cleared (a global one
        // would otherwise count as merged and drop the new map's local ones).
        for (auto& p : pending_) p.apply = false;
        if (places_) {
            places_->clear();
            loop_->reset();
        }
    }
    for (const auto& kf : r.newKeyFrames) {
        const auto tm = Clock::now();
        // Described first: mapping's triangulation search uses its words.
        if (places_) places_->add(*kf);
        auto job = mapping_.process(kf, frameId + static_cast<uint64_t>(std::max(0, config_.baLagFrames)));
        stages_.mapping += since(tm);
        if (job) {
            auto shared = std::make_shared<const BaJob>(std::move(*job));
            addPending(shared);
            out.baJobs.push_back(shared);
        }
        if (!places_ || kf->isBad()) continue;
        const auto tl = Clock::now();
        if (auto loop = loop_->detect(kf)) {
            for (auto& p : pending_) p.apply = false;
            out.loops.push_back(loop_->correct(*loop));
            tracking_.onMapCorrected();
            if (config_.globalBa.enabled) {
                // Due once its size is known: the lag grows with it.
                BaJob global = makeGlobalBaJob(map_, levels_, kf->id(), 0, config_.globalBa);
                global.applyAtFrame =
                    frameId + globalBaLagFrames(global.observations.size(), camera_.intrinsics().fps,
                                                config_.globalBaLagFrames, config_.globalBaObservationsPerSecond);
                if (!global.poses.empty()) {
                    auto shared = std::make_shared<const BaJob>(std::move(global));
                    addPending(shared);
                    out.baJobs.push_back(shared);
                }
            }
        }
        stages_.loopClosing += since(tl);
    }
    if (config_.baLagFrames == 0)
        if (auto s = applyDue(frameId, results); !s) return s.error();
    out.mapKeyFrames = map_.numKeyFrames();
    out.mapPoints = map_.numMapPoints();
    keyFramesAfterFrame_.store(out.mapKeyFrames);
    return out;
}

FrameOutcome SlamSystem::processFrame(uint64_t frameId, double timestamp, FrameFeatures features) {
    auto r = processFrame(frameId, timestamp, std::move(features), inline_);
    return r ? std::move(*r) : FrameOutcome{};
}

kpn::Status SlamSystem::finish(BaResultSource& results) {
    std::lock_guard lock(stateMutex_);
    return applyDue(UINT64_MAX, results);
}

kpn::Status SlamSystem::saveMap(const std::string& path) const {
    // Tracking waits only while the map is measured and encoded without
    // the keyframes' features: not for the buffer's page faults, the
    // features, the checksum or the disk.
    size_t size = 0;
    {
        std::lock_guard lock(stateMutex_);
        size = encodedMapSize(map_, camera_);
    }
    // Faulted in here, with room for what the map gains meanwhile.
    std::string bytes(size + size / 8 + 4096, '\0');
    DeferredFeatures features;
    {
        std::lock_guard lock(stateMutex_);
        features = encodeMapPayloadDeferred(map_, camera_, levels_, vocabulary_ ? vocabulary_->id() : 0, bytes);
    }
    fillMapFeatures(features, bytes);
    features = {};  // lets go of the features of keyframes culled meanwhile
    sealMap(bytes);
    return writeFileDurably(path, bytes);
}

kpn::Status SlamSystem::loadMap(const std::string& path) {
    std::lock_guard lock(stateMutex_);
    if (map_.numKeyFrames() > 0) return kpn::Error(path + ": a map can only be loaded before the first frame");
    auto info = slam::loadMap(path, map_, camera_, levels_, vocabulary_ ? vocabulary_->id() : 0);
    if (!info) return info.error();
    if (places_) places_->addAll();
    tracking_.startInMap();
    keyFramesAfterFrame_.store(map_.numKeyFrames());
    return {};
}

kpn::Status SlamSystem::setLocalisationOnly(bool on) {
    if (on && keyFramesAfterFrame_.load() == 0)
        return kpn::Error("localisation only needs a map to localise in, and the map is empty "
                          "(load one, or let mapping initialise first)");
    localisationOnly_.store(on);
    return {};
}

kpn::Status SlamSystem::finish() { return finish(inline_); }

SlamSystem::StageSeconds SlamSystem::stageSeconds() const {
    std::lock_guard lock(stateMutex_);
    return stages_;
}

Trajectory SlamSystem::trajectory() const {
    std::lock_guard lock(stateMutex_);
    Trajectory out;
    for (const auto& r : tracking_.records()) {
        const SE3 Tcw = r.Tcr * keyFramePose(*r.reference);
        out.push_back({r.timestamp, Tcw.inverse()});
    }
    return out;
}

Trajectory SlamSystem::keyFrameTrajectory() const {
    std::lock_guard lock(stateMutex_);
    Trajectory out;
    for (const auto& [id, kf] : map_.keyframes())
        if (!kf->isBad()) out.push_back({kf->timestamp(), kf->pose().inverse()});
    return out;
}

}  // namespace slam
