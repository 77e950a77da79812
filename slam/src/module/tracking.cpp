#include "slam/module/tracking.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "kpn/log.h"
#include "map_matching.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/module/place_recognition.h"
#include "slam/match/orb_matcher.h"
#include "slam/optimize/bundle_adjuster.h"
#include "slam/optimize/pose_optimizer.h"
#include "slam/solve/pnp.h"
#include "slam/solve/two_view.h"

namespace slam {

const char* toString(TrackingState s) {
    switch (s) {
        case TrackingState::NotInitialized: return "initializing";
        case TrackingState::Ok: return "tracking";
        case TrackingState::Lost: return "lost";
    }
    return "?";
}

namespace {
constexpr const char* kLog = "tracking";

uint64_t mixSeed(uint64_t seed, uint64_t id) { return seed ^ (0x9E3779B97F4A7C15ull * (id + 1)); }

// Standard deviation (map units, 1-pixel keypoint noise at level 0) of the
// camera centre along its worst-determined direction, from the Gauss-Newton
// information of the frame's inlier projections: the rotation is estimated
// jointly, so a translation the rotation can mimic (all points far, or in
// one corner of the image) shows as a large deviation however many inliers
// there are. Infinite when the information is singular.
double centreDeviation(const Frame& f, const ScaleLevels& levels, double fx, double fy) {
    const Eigen::Matrix3d R = f.pose().rotationMatrix();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    for (size_t i = 0; i < f.mapPoints.size(); ++i) {
        const auto& mp = f.mapPoints[i];
        if (!mp || f.outlier[i]) continue;
        const Eigen::Vector3d Xc = f.pose() * mp->position();
        if (Xc.z() <= 0) continue;
        const double iz = 1.0 / Xc.z();
        Eigen::Matrix<double, 2, 3> dproj;
        dproj << fx * iz, 0, -fx * Xc.x() * iz * iz, 0, fy * iz, -fy * Xc.y() * iz * iz;
        // Xc = R (Xw - c): derivatives by the centre c (world) and by a
        // rotation increment applied on the camera side.
        Eigen::Matrix<double, 2, 6> J;
        J.leftCols<3>() = -dproj * R;
        J.rightCols<3>() = -dproj * skew(Xc);
        const double w = static_cast<double>(levels.invSigma2[static_cast<size_t>(f.keysUn()[i].octave)]);
        H.noalias() += w * J.transpose() * J;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigH(H);
    if (eigH.eigenvalues()(0) <= 1e-12 * std::max(1.0, eigH.eigenvalues()(5)))
        return std::numeric_limits<double>::infinity();
    const Eigen::Matrix3d C = H.inverse().topLeftCorner<3, 3>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigC(C);
    return std::sqrt(std::max(0.0, eigC.eigenvalues()(2)));
}
}  // namespace

Tracking::Tracking(Map& map, const PinholeCamera& camera, const ScaleLevels& levels, TrackingParams params)
    : map_(map), camera_(camera), levels_(levels), params_(params) {}

Tracking::~Tracking() = default;

TrackingResult Tracking::track(std::unique_ptr<Frame> frame) {
    current_ = std::move(frame);
    TrackingResult out;
    if (backlogIni_ && current_->id() >= backlogDue_) localiseBacklog();

    if (state_ == TrackingState::NotInitialized) {
        if (!initialise(out)) {
            out.state = state_;
            keepForBacklog();
            last_ = std::move(current_);
            return out;
        }
    } else {
        bool ok = false;
        if (state_ == TrackingState::Ok) {
            if (velocity_ && last_ && last_->hasPose() && current_->id() > lastRelocFrameId_ + 1) {
                ok = trackWithMotionModel();
                if (!ok) ok = trackReferenceKeyFrame();
            } else {
                ok = trackReferenceKeyFrame();
            }
        } else {
            ok = relocalise();
        }
        current_->referenceKeyFrame = referenceKf_;
        if (ok) ok = trackLocalMap();

        if (!ok) {
            if (!localisationOnly_ && map_.numKeyFrames() <= static_cast<size_t>(params_.resetKeyFrames)) {
                KPN_LOG_WARN(kLog) << "frame " << current_->id() << ": lost with " << map_.numKeyFrames()
                                   << " keyframes, resetting the map";
                reset();
                // Not in reset(): a rejected initial map resets too, and
                // the frames kept while initialising stay useful then.
                backlog_.clear();
                backlogIni_.reset();
                backlogCur_.reset();
                out.mapReset = true;
                out.state = state_;
                last_.reset();
                return out;
            }
            if (state_ == TrackingState::Ok)
                KPN_LOG_INFO(kLog) << "frame " << current_->id() << ": tracking lost";
            state_ = TrackingState::Lost;
            velocity_.reset();
            out.state = state_;
            last_ = std::move(current_);
            return out;
        }
        if (state_ == TrackingState::Lost)
            KPN_LOG_INFO(kLog) << "frame " << current_->id() << ": relocalised";
        state_ = TrackingState::Ok;

        if (last_ && last_->hasPose())
            velocity_ = current_->pose() * last_->pose().inverse();
        else
            velocity_.reset();

        // Outliers carry no information forward.
        for (size_t i = 0; i < current_->mapPoints.size(); ++i) {
            auto& mp = current_->mapPoints[i];
            if (mp && mp->numObservations() < 1) mp.reset();
        }
        if (!localisationOnly_ && needNewKeyFrame()) out.newKeyFrames.push_back(createKeyFrame());
        for (size_t i = 0; i < current_->mapPoints.size(); ++i)
            if (current_->outlier[i]) current_->mapPoints[i].reset();
    }

    out.state = state_;
    out.Tcw = current_->pose();
    out.inliers = matchesInliers_;
    if (!current_->referenceKeyFrame) current_->referenceKeyFrame = referenceKf_;
    records_.push_back({current_->id(), current_->timestamp(), current_->referenceKeyFrame,
                        current_->pose() * current_->referenceKeyFrame->pose().inverse()});
    last_ = std::move(current_);
    return out;
}

bool Tracking::initialise(TrackingResult& out) {
    if (!initial_) {
        if (current_->numFeatures() > params_.minInitFeatures) {
            initial_ = std::make_unique<Frame>(*current_);
            initPrevMatched_.clear();
            for (const auto& kp : initial_->keysUn()) initPrevMatched_.push_back(kp.pt);
        }
        return false;
    }
    if (current_->numFeatures() <= params_.minInitFeatures) {
        initial_.reset();
        return false;
    }
    const int n = searchForInitialization(initial_->keysUn(), initial_->descriptors(), current_->keysUn(),
                                          current_->descriptors(), current_->grid(), initPrevMatched_,
                                          initMatches_, 0.9f, true, 100);
    KPN_LOG_DEBUG(kLog) << "init: ref " << initial_->id() << " cur " << current_->id() << " matches " << n;
    if (n < params_.minInitMatches) {
        initial_.reset();
        return false;
    }
    std::vector<cv::Point2f> p1, p2;
    for (const auto& kp : initial_->keysUn()) p1.push_back(kp.pt);
    for (const auto& kp : current_->keysUn()) p2.push_back(kp.pt);
    TwoViewParams tv;
    tv.seed = mixSeed(params_.seed, current_->id());
    auto rec = reconstructTwoView(p1, p2, initMatches_, camera_.Keigen(), tv);
    if (!rec) return false;
    KPN_LOG_DEBUG(kLog) << "init: reconstructed ref " << initial_->id() << " cur " << current_->id() << " H " << rec->usedHomography
                        << " good " << rec->nGood << " parallax " << rec->parallaxDeg;
    createInitialMap(rec->points, rec->triangulated, rec->T21, out);
    return state_ == TrackingState::Ok;
}

void Tracking::createInitialMap(const std::vector<Eigen::Vector3d>& points, const std::vector<char>& triangulated,
                                const SE3& T21, TrackingResult& out) {
    initial_->setPose(SE3());
    current_->setPose(T21);
    auto kfIni = std::make_shared<KeyFrame>(map_.nextKeyFrameId(), *initial_);
    auto kfCur = std::make_shared<KeyFrame>(map_.nextKeyFrameId(), *current_);
    for (size_t i = 0; i < initMatches_.size(); ++i) {
        const int j = initMatches_[i];
        if (j < 0 || !triangulated[i]) continue;
        auto mp = std::make_shared<MapPoint>(map_.nextMapPointId(), points[i], kfCur);
        kfIni->setMapPoint(static_cast<int>(i), mp);
        kfCur->setMapPoint(j, mp);
        mp->addObservation(kfIni, static_cast<int>(i));
        mp->addObservation(kfCur, j);
        mp->computeDistinctiveDescriptor();
        mp->updateNormalAndDepth(levels_);
        current_->mapPoints[static_cast<size_t>(j)] = mp;
        map_.addMapPoint(mp);
    }
    map_.addKeyFrame(kfIni);
    map_.addKeyFrame(kfCur);
    map_.setFirstKeyFrame(kfIni);
    kfIni->updateConnections();
    kfCur->updateConnections();

    // Initial bundle adjustment over both keyframes, the first one fixed.
    {
        std::vector<BAPose> poses = {{kfIni->pose(), true}, {kfCur->pose(), false}};
        std::vector<BAPoint> pts;
        std::vector<BAObservation> obs;
        std::vector<MapPointPtr> mps;
        for (const auto& [id, mp] : map_.mapPoints()) {
            const int pi = static_cast<int>(pts.size());
            pts.push_back({mp->position(), false});
            mps.push_back(mp);
            int k = 0;
            for (const auto& kf : {kfIni, kfCur}) {
                const int idx = mp->indexIn(*kf);
                const auto& kp = kf->keysUn()[static_cast<size_t>(idx)];
                obs.push_back({k, pi, Eigen::Vector2d(kp.pt.x, kp.pt.y),
                               static_cast<double>(levels_.invSigma2[static_cast<size_t>(kp.octave)])});
                ++k;
            }
        }
        BAOptions opt;
        opt.iterations = 20;
        opt.removeOutliers = false;
        bundleAdjust(poses, pts, obs, camera_.Keigen(), opt);
        kfCur->setPose(poses[1].Tcw);
        for (size_t i = 0; i < mps.size(); ++i) mps[i]->setPosition(pts[i].Xw);
    }

    const double medianDepth = kfIni->sceneMedianDepth();
    if (medianDepth <= 0 || kfCur->trackedMapPoints(1) < 100) {
        KPN_LOG_INFO(kLog) << "frame " << current_->id() << ": initial map rejected (median depth " << medianDepth
                           << ", " << kfCur->trackedMapPoints(1) << " points)";
        reset();
        return;
    }
    const double inv = 1.0 / medianDepth;
    SE3 Tc = kfCur->pose();
    Tc.translation() *= inv;
    kfCur->setPose(Tc);
    for (const auto& [id, mp] : map_.mapPoints()) {
        mp->setPosition(mp->position() * inv);
        mp->updateNormalAndDepth(levels_);
    }
    current_->setPose(Tc);
    for (size_t j = 0; j < current_->mapPoints.size(); ++j) current_->mapPoints[j] = kfCur->mapPoint(static_cast<int>(j));

    // The initial frame's record, then the current one's (pushed by track()).
    records_.push_back({initial_->id(), initial_->timestamp(), kfIni, SE3()});
    if (!backlog_.empty()) {
        backlogIni_ = kfIni;
        backlogCur_ = kfCur;
        backlogDue_ = current_->id() + 1 + static_cast<uint64_t>(std::max(0, params_.backlogDelayFrames));
    }
    lastKf_ = kfCur;
    referenceKf_ = kfCur;
    current_->referenceKeyFrame = kfCur;
    lastKfFrameId_ = current_->id();
    localKeyFrames_ = {kfCur, kfIni};
    localPoints_.clear();
    for (const auto& [id, mp] : map_.mapPoints()) localPoints_.push_back(mp);
    // The motion model starts from the initial pair's motion, spread evenly
    // over the frames between them: the next frame is then tracked from a
    // predicted pose. Without it that frame is matched by projection from
    // the current frame's pose, and where the camera moves fast (KITTI-200,
    // 0.86 m per frame, forward) most points fall outside the search
    // window: frame 2 kept 65 of 213 points and, with RANSAC seeds 1 and 2,
    // the map was lost and re-initialised 3 and 7 frames later.
    const double pairFrames = static_cast<double>(current_->id() - initial_->id());
    velocity_ = SE3::exp(Tc.log() / std::max(1.0, pairFrames));  // the initial frame is the origin
    state_ = TrackingState::Ok;
    matchesInliers_ = kfCur->trackedMapPoints(1);
    out.newKeyFrames = {kfIni, kfCur};
    KPN_LOG_INFO(kLog) << "frame " << current_->id() << ": initialised with " << map_.numMapPoints() << " points";
    initial_.reset();
}

int Tracking::optimizeCurrentPose() { return optimizeFramePose(*current_); }

int Tracking::optimizeFramePose(Frame& f) const {
    std::vector<PoseObservation> obs;
    std::vector<size_t> idx;
    for (size_t i = 0; i < f.mapPoints.size(); ++i) {
        const auto& mp = f.mapPoints[i];
        if (!mp) continue;
        const auto& kp = f.keysUn()[i];
        obs.push_back({mp->position(), Eigen::Vector2d(kp.pt.x, kp.pt.y),
                       static_cast<double>(levels_.invSigma2[static_cast<size_t>(kp.octave)])});
        idx.push_back(i);
    }
    if (obs.size() < 3) return 0;
    std::vector<char> outl(obs.size(), 0);
    SE3 T = f.pose();
    const int inl = optimizePose(T, obs, camera_.Keigen(), outl);
    f.setPose(T);
    std::fill(f.outlier.begin(), f.outlier.end(), 0);
    for (size_t k = 0; k < idx.size(); ++k) f.outlier[idx[k]] = outl[k];
    return inl;
}

void Tracking::keepForBacklog() {
    if (params_.initBacklogFrames <= 0) return;
    auto kept = std::make_unique<Frame>(*current_);
    kept->releaseImage();
    backlog_.push_back(std::move(kept));
    if (backlog_.size() > static_cast<size_t>(params_.initBacklogFrames)) backlog_.erase(backlog_.begin());
}

int Tracking::localiseAgainst(Frame& f, const SE3& guess, const std::vector<KeyFramePtr>& kfs) const {
    // Reads the map only: no visibility counters or tracking scratch of the
    // points change, so what follows initialisation is as without it.
    auto clear = [&f] {
        std::fill(f.mapPoints.begin(), f.mapPoints.end(), nullptr);
        std::fill(f.outlier.begin(), f.outlier.end(), 0);
    };
    auto dropOutliers = [&f] {
        for (size_t i = 0; i < f.mapPoints.size(); ++i)
            if (f.outlier[i]) {
                f.mapPoints[i].reset();
                f.outlier[i] = 0;
            }
    };
    f.setPose(guess);
    clear();
    int n = 0;
    for (const auto& kf : kfs) n += matching::searchFromKeyFrame(f, *kf, 15.0, matching::kThHigh);
    if (n < 20) {
        clear();
        n = 0;
        for (const auto& kf : kfs) n += matching::searchFromKeyFrame(f, *kf, 30.0, matching::kThHigh);
    }
    if (n < 20) return 0;
    if (optimizeFramePose(f) < 10) return 0;
    dropOutliers();
    // With the refined pose, a narrow search picks up what the wide one missed.
    for (const auto& kf : kfs) matching::searchFromKeyFrame(f, *kf, 3.0, matching::kThHigh);
    const int good = optimizeFramePose(f);
    dropOutliers();
    return good;
}

void Tracking::localiseBacklog() {
    const auto started = std::chrono::steady_clock::now();
    const KeyFramePtr kfIni = backlogIni_, kfCur = backlogCur_;
    backlogIni_.reset();
    backlogCur_.reset();
    const uint64_t ref = kfIni->frameId(), cur = kfCur->frameId();
    std::vector<KeyFramePtr> kfs;
    for (const auto& [id, kf] : map_.keyframes())
        if (!kf->isBad()) kfs.push_back(kf);
    std::vector<FrameRecord> found;
    // The initial map's scale: its median depth seen from the reference frame.
    const double depth = kfIni->sceneMedianDepth();
    if (!(depth > 0)) {
        backlog_.clear();
        return;
    }
    // Outwards from the reference frame: each frame starts from its
    // neighbour's estimate moved by the chain's last motion.
    auto chain = [&](auto first, auto last) {
        SE3 prev = keyFramePose(*kfIni);
        std::optional<SE3> velocity;
        for (auto it = first; it != last; ++it) {
            Frame& f = **it;
            const SE3 guess = velocity ? *velocity * prev : prev;
            const int inliers = localiseAgainst(f, guess, kfs);
            const double dev = inliers > 0 ? centreDeviation(f, levels_, camera_.fx(), camera_.fy()) / depth : 0;
            KPN_LOG_DEBUG(kLog) << "backlog: frame " << f.id() << " " << inliers << " inliers, centre sd " << dev
                                << " of the scene depth";
            if (inliers < params_.minBacklogInliers || !(dev <= params_.maxBacklogCentreDeviation)) break;
            velocity = f.pose() * prev.inverse();
            prev = f.pose();
            // Attached to the nearer keyframe of the pair, so it follows the
            // map's later adjustments as tracked frames do.
            const KeyFramePtr& r = (f.id() - std::min(f.id(), ref)) * 2 <= cur - ref ? kfIni : kfCur;
            found.push_back({f.id(), f.timestamp(), r, f.pose() * keyFramePose(*r).inverse()});
        }
    };
    // backlog_ is in frame order and holds the reference frame itself.
    auto refIt = std::find_if(backlog_.begin(), backlog_.end(), [&](const auto& f) { return f->id() >= ref; });
    auto nextIt = std::find_if(refIt, backlog_.end(), [&](const auto& f) { return f->id() > ref; });
    auto endIt = std::find_if(nextIt, backlog_.end(), [&](const auto& f) { return f->id() >= cur; });
    chain(std::make_reverse_iterator(refIt), backlog_.rend());
    chain(nextIt, endIt);
    const size_t candidates = static_cast<size_t>((refIt - backlog_.begin()) + (endIt - nextIt));
    if (candidates > 0)
        KPN_LOG_INFO(kLog) << "frame " << (current_ ? current_->id() : cur) << ": localised " << found.size() << " of "
                           << candidates << " frames seen while initialising, against " << kfs.size() << " keyframes, in "
                           << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count()
                           << " ms";
    backlog_.clear();
    // Into the records in frame order.
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.frameId < b.frameId; });
    const auto mid = static_cast<std::ptrdiff_t>(records_.size());
    records_.insert(records_.end(), found.begin(), found.end());
    std::inplace_merge(records_.begin(), records_.begin() + mid, records_.end(),
                       [](const auto& a, const auto& b) { return a.frameId < b.frameId; });
}

namespace {
// Drops outliers from the frame; returns matches whose points are in the map.
int discardOutliers(Frame& f) {
    int n = 0;
    for (size_t i = 0; i < f.mapPoints.size(); ++i) {
        auto& mp = f.mapPoints[i];
        if (!mp) continue;
        if (f.outlier[i]) {
            mp->track.inView = false;
            mp->track.lastFrameSeen = f.id();
            mp.reset();
            f.outlier[i] = 0;
        } else if (mp->numObservations() > 0) {
            ++n;
        }
    }
    return n;
}
}  // namespace

bool Tracking::trackWithMotionModel() {
    current_->setPose(*velocity_ * last_->pose());
    std::fill(current_->mapPoints.begin(), current_->mapPoints.end(), nullptr);
    int n = matching::searchFromLastFrame(*current_, *last_, 15.0);
    if (n < 20) {
        std::fill(current_->mapPoints.begin(), current_->mapPoints.end(), nullptr);
        n = matching::searchFromLastFrame(*current_, *last_, 30.0);
    }
    if (n < 20) return false;
    optimizeCurrentPose();
    return discardOutliers(*current_) >= 10;
}

bool Tracking::trackReferenceKeyFrame() {
    if (!referenceKf_ || !last_ || !last_->hasPose()) return false;
    current_->setPose(last_->pose());
    std::fill(current_->mapPoints.begin(), current_->mapPoints.end(), nullptr);
    int n = matching::searchFromKeyFrame(*current_, *referenceKf_, 30.0, matching::kThHigh);
    if (n < 15) return false;
    optimizeCurrentPose();
    return discardOutliers(*current_) >= 10;
}

void Tracking::updateLocalMap() {
    // Keyframes that observe the frame's points, weighted by how many.
    std::map<uint64_t, std::pair<KeyFramePtr, int>> counter;
    for (auto& mp : current_->mapPoints) {
        if (!mp) continue;
        if (mp->isBad()) { mp.reset(); continue; }
        for (const auto& [kid, o] : mp->observations()) {
            auto& c = counter[kid];
            c.first = o.keyframe;
            ++c.second;
        }
    }
    if (counter.empty()) return;
    localKeyFrames_.clear();
    const uint64_t fid = current_->id();
    int maxCount = 0;
    KeyFramePtr best;
    for (auto& [kid, c] : counter) {
        if (c.first->isBad()) continue;
        if (c.second > maxCount) { maxCount = c.second; best = c.first; }
        localKeyFrames_.push_back(c.first);
        c.first->localForFrame = fid;
    }
    const size_t direct = localKeyFrames_.size();
    for (size_t i = 0; i < direct && localKeyFrames_.size() < static_cast<size_t>(params_.localKeyFrameLimit); ++i) {
        const KeyFramePtr kf = localKeyFrames_[i];
        for (const auto& n : kf->bestCovisibles(10))
            if (!n->isBad() && n->localForFrame != fid) {
                n->localForFrame = fid;
                localKeyFrames_.push_back(n);
                break;
            }
        for (const auto& [cid, child] : kf->children())
            if (!child->isBad() && child->localForFrame != fid) {
                child->localForFrame = fid;
                localKeyFrames_.push_back(child->shared_from_this());
                break;
            }
        const auto& parent = kf->parent();
        if (parent && !parent->isBad() && parent->localForFrame != fid) {
            parent->localForFrame = fid;
            localKeyFrames_.push_back(parent);
        }
    }
    if (best) {
        referenceKf_ = best;
        current_->referenceKeyFrame = best;
    }
    localPoints_.clear();
    for (const auto& kf : localKeyFrames_)
        for (const auto& mp : kf->mapPoints()) {
            if (!mp || mp->isBad() || mp->track.localForFrame == fid) continue;
            mp->track.localForFrame = fid;
            localPoints_.push_back(mp);
        }
}

void Tracking::searchLocalPoints() {
    const uint64_t fid = current_->id();
    for (auto& mp : current_->mapPoints) {
        if (!mp) continue;
        if (mp->isBad()) { mp.reset(); continue; }
        mp->increaseVisible();
        mp->track.lastFrameSeen = fid;
        mp->track.inView = false;
    }
    int toMatch = 0;
    for (const auto& mp : localPoints_) {
        if (mp->track.lastFrameSeen == fid || mp->isBad()) continue;
        if (current_->isInFrustum(*mp, 0.5)) {
            mp->increaseVisible();
            ++toMatch;
        }
    }
    if (toMatch == 0) return;
    const double th = (current_->id() < lastRelocFrameId_ + 2) ? 5.0 : 1.0;
    matching::searchLocalPoints(*current_, localPoints_, th, 0.8f);
}

bool Tracking::trackLocalMap() {
    updateLocalMap();
    searchLocalPoints();
    optimizeCurrentPose();
    matchesInliers_ = 0;
    for (size_t i = 0; i < current_->mapPoints.size(); ++i) {
        const auto& mp = current_->mapPoints[i];
        if (!mp) continue;
        if (!current_->outlier[i]) {
            mp->increaseFound();
            if (mp->numObservations() > 0) ++matchesInliers_;
        }
    }
    if (current_->id() < lastRelocFrameId_ + static_cast<uint64_t>(params_.maxFramesBetweenKeyFrames) &&
        matchesInliers_ < 50)
        return false;
    return matchesInliers_ >= params_.minTrackedInliers;
}

std::vector<KeyFramePtr> Tracking::relocalisationCandidates() {
    if (places_) return places_->relocalisationCandidates(places_->describe(current_->descriptors()).bow);
    // No vocabulary: a bounded search over the most recent keyframes.
    std::vector<KeyFramePtr> candidates;
    for (auto it = map_.keyframes().rbegin(); it != map_.keyframes().rend() && candidates.size() < 20; ++it)
        if (!it->second->isBad()) candidates.push_back(it->second);
    return candidates;
}

bool Tracking::relocalise() {
    std::optional<BowDescription> described;
    if (places_) described = places_->describe(current_->descriptors());
    for (const auto& kf : relocalisationCandidates()) {
        std::vector<MapPointPtr> matches;
        const int n = places_ ? places_->matchToKeyFrame(*described, current_->descriptors(), current_->keysUn(), *kf,
                                                         matches, 0.75)
                              : matching::matchFrameToKeyFrame(*current_, *kf, 0.75f, matches);
        if (n < 15) continue;
        if (relocaliseAgainst(kf, std::move(matches))) return true;
    }
    return false;
}

bool Tracking::relocaliseAgainst(const KeyFramePtr& kf, std::vector<MapPointPtr> matches) {
    const Eigen::Matrix3d K = camera_.Keigen();
    std::vector<Eigen::Vector3d> world;
    std::vector<Eigen::Vector2d> px;
    std::vector<size_t> idx;
    for (size_t i = 0; i < matches.size(); ++i) {
        if (!matches[i]) continue;
        world.push_back(matches[i]->position());
        px.emplace_back(current_->keysUn()[i].pt.x, current_->keysUn()[i].pt.y);
        idx.push_back(i);
    }
    auto pnp = solvePnpRansac(world, px, K, 2.0 * 2.4477, 300, 0.99, mixSeed(params_.seed, current_->id() * 131 + kf->id()));
    if (!pnp || pnp->inliers.size() < 10) return false;
    current_->setPose(pnp->Tcw);
    std::fill(current_->mapPoints.begin(), current_->mapPoints.end(), nullptr);
    for (int k : pnp->inliers) current_->mapPoints[idx[static_cast<size_t>(k)]] = matches[idx[static_cast<size_t>(k)]];
    int good = optimizeCurrentPose();
    if (good < 10) return false;
    discardOutliers(*current_);
    if (good < 50) {
        // ORB-SLAM2: a wide guided search, then a narrow one if still short.
        matching::searchFromKeyFrame(*current_, *kf, 10.0, 100);
        good = optimizeCurrentPose();
        discardOutliers(*current_);
        if (good > 30 && good < 50) {
            matching::searchFromKeyFrame(*current_, *kf, 3.0, 64);
            good = optimizeCurrentPose();
            discardOutliers(*current_);
        }
    }
    if (good < 50) return false;
    lastRelocFrameId_ = current_->id();
    referenceKf_ = kf;
    return true;
}

void Tracking::onMapCorrected() {
    if (!last_ || !last_->hasPose() || records_.empty() || records_.back().frameId != last_->id()) return;
    const auto& r = records_.back();
    last_->setPose(r.Tcr * keyFramePose(*r.reference));
}

void setCameraRate(TrackingParams& params, double fps, double mappingBusySeconds) {
    params.maxFramesBetweenKeyFrames = std::max(1, static_cast<int>(std::lround(fps)));
    // Frames inside the busy time are skipped; the small epsilon keeps 0.1 s
    // at 20 Hz two frames although 0.1 * 20 is not exactly 2 in binary.
    const int busy = static_cast<int>(std::floor(mappingBusySeconds * fps + 1e-9));
    params.minFramesBetweenKeyFrames = std::max(1, busy + 1);
}

bool Tracking::needNewKeyFrame() const {
    if (current_->id() < lastRelocFrameId_ + static_cast<uint64_t>(params_.relocConfirmFrames) &&
        map_.numKeyFrames() > static_cast<size_t>(params_.maxFramesBetweenKeyFrames))
        return false;
    const int minObs = map_.numKeyFrames() <= 2 ? 2 : 3;
    const int refMatches = referenceKf_->trackedMapPoints(minObs);
    const bool c1a = current_->id() >= lastKfFrameId_ + static_cast<uint64_t>(params_.maxFramesBetweenKeyFrames);
    // Local mapping is "busy" for a fixed number of frames after a keyframe
    // (setCameraRate()), so the decision does not depend on timing.
    const bool c1b = current_->id() >= lastKfFrameId_ + static_cast<uint64_t>(params_.minFramesBetweenKeyFrames);
    const bool c2 = matchesInliers_ < static_cast<int>(static_cast<float>(refMatches) * params_.refRatio) &&
                    matchesInliers_ > 15;
    return (c1a || c1b) && c2;
}

KeyFramePtr Tracking::createKeyFrame() {
    auto kf = std::make_shared<KeyFrame>(map_.nextKeyFrameId(), *current_);
    referenceKf_ = kf;
    current_->referenceKeyFrame = kf;
    lastKf_ = kf;
    lastKfFrameId_ = current_->id();
    return kf;
}

void Tracking::reset() {
    map_.clear();
    state_ = TrackingState::NotInitialized;
    initial_.reset();
    velocity_.reset();
    referenceKf_.reset();
    lastKf_.reset();
    localKeyFrames_.clear();
    localPoints_.clear();
    records_.clear();
}

}  // namespace slam
