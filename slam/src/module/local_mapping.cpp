#include "slam/module/local_mapping.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "kpn/log.h"
#include "map_matching.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/module/place_recognition.h"
#include "slam/optimize/bundle_adjuster.h"
#include "two_view_geometry.h"

namespace slam {

LocalMapping::LocalMapping(Map& map, const ScaleLevels& levels, LocalMappingParams params)
    : map_(map), levels_(levels), params_(params) {}

std::optional<BaJob> LocalMapping::process(const KeyFramePtr& kf, uint64_t applyAtFrame) {
    LocalMappingStats s;
    processNewKeyFrame(kf);
    s.culledPoints = cullRecentPoints(kf);
    s.newPoints = createNewPoints(kf);
    s.fusedPoints = searchInNeighbours(kf);
    if (params_.cullKeyFrames) s.culledKeyFrames = cullKeyFrames(kf);
    map_.purgeBad();
    totals_.newPoints += s.newPoints;
    totals_.culledPoints += s.culledPoints;
    totals_.fusedPoints += s.fusedPoints;
    totals_.culledKeyFrames += s.culledKeyFrames;
    ++processed_;
    if (!params_.localBundleAdjustment || map_.numKeyFrames() <= 2) return std::nullopt;
    if (params_.baEveryKeyFrames > 1 && processed_ % static_cast<uint64_t>(params_.baEveryKeyFrames) != 0)
        return std::nullopt;
    BaJob job = makeBaJob(kf);
    job.applyAtFrame = applyAtFrame;
    job.firstNewKeyFrameId = map_.peekNextKeyFrameId();
    job.firstNewPointId = map_.peekNextMapPointId();
    return job;
}

bool addBaPoint(BaJob& job, const MapPoint& mp, const std::map<uint64_t, int>& poseIndex, const ScaleLevels& levels) {
    const int pi = static_cast<int>(job.points.size());
    bool seen = false;
    for (const auto& [kid, o] : mp.observations()) {
        auto it = poseIndex.find(kid);
        if (it == poseIndex.end()) continue;
        const auto& kp = o.keyframe->keysUn()[static_cast<size_t>(o.index)];
        job.observations.push_back({it->second, pi, Eigen::Vector2d(kp.pt.x, kp.pt.y),
                                    static_cast<double>(levels.invSigma2[static_cast<size_t>(kp.octave)])});
        seen = true;
    }
    if (!seen) return false;
    job.points.push_back({mp.position(), false});
    job.pointIds.push_back(mp.id());
    return true;
}

BaSolution solveBaJob(const BaJob& job) {
    BaSolution sol;
    sol.keyFrameId = job.keyFrameId;
    sol.global = job.global;
    sol.poses = job.poses;
    sol.points = job.points;
    const BAResult r = bundleAdjust(sol.poses, sol.points, job.observations, job.K, job.options);
    sol.outlierObservation = r.outlierObservation;
    return sol;
}

Propagated propagateCorrections(Map& map, const ScaleLevels& levels, MovedKeyFrames& moved, uint64_t firstKeyFrameId,
                                uint64_t firstPointId, const std::function<bool(uint64_t)>& skipPoint) {
    Propagated n;
    const auto& kfs = map.keyframes();
    // Parents come first in id order almost always; the repeat covers one
    // re-parented to a younger keyframe by culling.
    for (bool progress = true; progress;) {
        progress = false;
        for (auto it = kfs.lower_bound(firstKeyFrameId); it != kfs.end(); ++it) {
            const auto& [id, kf] = *it;
            if (kf->isBad() || moved.count(id) || !kf->parent()) continue;
            auto p = moved.find(kf->parent()->id());
            if (p == moved.end()) continue;
            const SE3 before = kf->pose();
            const SE3 after = before * p->second.first.inverse() * p->second.second;
            kf->setPose(after);
            moved.emplace(id, std::make_pair(before, after));
            ++n.keyFrames;
            progress = true;
        }
    }
    const auto& mps = map.mapPoints();
    for (auto it = mps.lower_bound(firstPointId); it != mps.end(); ++it) {
        const auto& [id, mp] = *it;
        if (mp->isBad() || (skipPoint && skipPoint(id))) continue;
        const std::pair<SE3, SE3>* m = nullptr;
        if (const auto& ref = mp->referenceKeyFrame(); ref)
            if (auto r = moved.find(ref->id()); r != moved.end()) m = &r->second;
        for (auto o = mp->observations().begin(); !m && o != mp->observations().end(); ++o)
            if (auto r = moved.find(o->first); r != moved.end()) m = &r->second;
        if (!m) continue;
        mp->setPosition(m->second.inverse() * (m->first * mp->position()));
        mp->updateNormalAndDepth(levels);
        ++n.points;
    }
    return n;
}

int eraseOutlierObservations(Map& map, const BaJob& job, const BaSolution& sol) {
    const auto& kfs = map.keyframes();
    const auto& mps = map.mapPoints();
    int outliers = 0;
    for (size_t k = 0; k < job.observations.size() && k < sol.outlierObservation.size(); ++k) {
        if (!sol.outlierObservation[k]) continue;
        const auto& o = job.observations[k];
        auto kit = kfs.find(job.poseIds[static_cast<size_t>(o.pose)]);
        auto mit = mps.find(job.pointIds[static_cast<size_t>(o.point)]);
        if (kit == kfs.end() || mit == mps.end()) continue;
        const KeyFramePtr& kf = kit->second;
        const MapPointPtr mp = mit->second;
        if (kf->isBad() || mp->isBad()) continue;
        const int idx = mp->indexIn(*kf);
        if (idx < 0) continue;
        kf->eraseMapPoint(idx);
        mp->eraseObservation(*kf);
        ++outliers;
    }
    return outliers;
}

int LocalMapping::apply(const BaJob& job, const BaSolution& sol) {
    const auto& kfs = map_.keyframes();
    const auto& mps = map_.mapPoints();
    const int outliers = eraseOutlierObservations(map_, job, sol);
    MovedKeyFrames moved;
    for (size_t i = 0; i < job.poses.size(); ++i) {
        if (job.poses[i].fixed) continue;
        auto kit = kfs.find(job.poseIds[i]);
        if (kit == kfs.end() || kit->second->isBad()) continue;
        const SE3 before = kit->second->pose();
        kit->second->setPose(sol.poses[i].Tcw);
        moved.emplace(job.poseIds[i], std::make_pair(before, sol.poses[i].Tcw));
    }
    for (size_t i = 0; i < job.points.size(); ++i) {
        auto mit = mps.find(job.pointIds[i]);
        if (mit == mps.end() || mit->second->isBad()) continue;
        mit->second->setPosition(sol.points[i].Xw);
        mit->second->updateNormalAndDepth(levels_);
    }
    // What was built on the old poses while the adjustment was in flight
    // (keyframes and points of the frames up to its due frame) moves with it.
    if (params_.propagateLocalBa) {
        const Propagated p = propagateCorrections(map_, levels_, moved, job.firstNewKeyFrameId, job.firstNewPointId);
        totals_.propagatedKeyFrames += p.keyFrames;
        totals_.propagatedPoints += p.points;
    }
    totals_.baOutliers += outliers;
    map_.purgeBad();
    return outliers;
}

void LocalMapping::processNewKeyFrame(const KeyFramePtr& kf) {
    for (int i = 0; i < kf->numFeatures(); ++i) {
        const MapPointPtr mp = kf->mapPoint(i);
        if (!mp) continue;
        if (mp->isBad()) {
            kf->eraseMapPoint(i);
            continue;
        }
        if (!mp->isObservedBy(*kf)) {
            mp->addObservation(kf, i);
            mp->updateNormalAndDepth(levels_);
            mp->computeDistinctiveDescriptor();
        } else if (mp->indexIn(*kf) != i) {
            kf->eraseMapPoint(i);  // a second feature claiming the same point
        } else {
            recentPoints_.push_back(mp);  // created with this keyframe (initial map)
        }
    }
    kf->updateConnections();
    map_.addKeyFrame(kf);
}

int LocalMapping::cullRecentPoints(const KeyFramePtr& kf) {
    int culled = 0;
    const uint64_t cur = kf->id();
    for (auto it = recentPoints_.begin(); it != recentPoints_.end();) {
        const MapPointPtr& mp = *it;
        if (mp->isBad()) {
            it = recentPoints_.erase(it);
        } else if (mp->foundRatio() < 0.25f || (cur >= mp->firstKeyFrameId() + 2 && mp->numObservations() <= 2)) {
            mp->setBad();
            ++culled;
            it = recentPoints_.erase(it);
        } else if (cur >= mp->firstKeyFrameId() + 3) {
            it = recentPoints_.erase(it);
        } else {
            ++it;
        }
    }
    return culled;
}

int LocalMapping::createNewPoints(const KeyFramePtr& kf) {
    const auto neighbours = kf->bestCovisibles(static_cast<size_t>(params_.triangulationNeighbours));
    const PinholeCamera& cam = kf->camera();
    const Eigen::Matrix3d K = cam.Keigen();
    const SE3 T1 = kf->pose();
    const Eigen::Vector3d O1 = kf->centre();
    const double ratioFactor = 1.5 * static_cast<double>(levels_.scaleFactor);
    int created = 0;
    for (const auto& kf2 : neighbours) {
        const Eigen::Vector3d O2 = kf2->centre();
        const double baseline = (O2 - O1).norm();
        const double medianDepth = kf2->sceneMedianDepth();
        if (medianDepth <= 0 || baseline / medianDepth < 0.01) continue;
        const SE3 T2 = kf2->pose();
        const Eigen::Matrix3d F21 = fundamental21(T1, T2, K);
        const bool byWords = places_ && params_.bowTriangulation;
        const BowDescription* words1 = byWords ? places_->find(kf->id()) : nullptr;
        const BowDescription* words2 = byWords ? places_->find(kf2->id()) : nullptr;
        const auto pairs = matching::searchForTriangulation(*kf, *kf2, F21, words1 ? &words1->features : nullptr,
                                                            words2 ? &words2->features : nullptr);
        for (const auto& [i1, i2] : pairs) {
            if (kf->mapPoint(i1) || kf2->mapPoint(i2)) continue;
            const auto& kp1 = kf->keysUn()[static_cast<size_t>(i1)];
            const auto& kp2 = kf2->keysUn()[static_cast<size_t>(i2)];
            const Eigen::Vector3d r1 = cam.unproject({kp1.pt.x, kp1.pt.y});
            const Eigen::Vector3d r2 = cam.unproject({kp2.pt.x, kp2.pt.y});
            const Eigen::Vector3d ray1 = T1.rotation().conjugate() * r1;
            const Eigen::Vector3d ray2 = T2.rotation().conjugate() * r2;
            const double cosParallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
            if (!(cosParallax > 0 && cosParallax < 0.9998)) continue;
            const auto X = triangulateNormalised(T1, T2, r1.head<2>(), r2.head<2>());
            if (!X) continue;
            const Eigen::Vector3d x3D = *X;
            const Eigen::Vector3d p1 = T1 * x3D, p2 = T2 * x3D;
            if (p1.z() <= 0 || p2.z() <= 0) continue;
            const Eigen::Vector2d u1 = cam.project(p1), u2 = cam.project(p2);
            const double e1 = (u1 - Eigen::Vector2d(kp1.pt.x, kp1.pt.y)).squaredNorm();
            const double e2 = (u2 - Eigen::Vector2d(kp2.pt.x, kp2.pt.y)).squaredNorm();
            if (e1 > 5.991 * static_cast<double>(levels_.sigma2[static_cast<size_t>(kp1.octave)])) continue;
            if (e2 > 5.991 * static_cast<double>(levels_.sigma2[static_cast<size_t>(kp2.octave)])) continue;
            const double d1 = (x3D - O1).norm(), d2 = (x3D - O2).norm();
            if (d1 == 0 || d2 == 0) continue;
            const double ratioDist = d2 / d1;
            const double ratioOctave = static_cast<double>(levels_.scale[static_cast<size_t>(kp1.octave)] /
                                                           levels_.scale[static_cast<size_t>(kp2.octave)]);
            if (ratioDist * ratioFactor < ratioOctave || ratioDist > ratioOctave * ratioFactor) continue;
            auto mp = std::make_shared<MapPoint>(map_.nextMapPointId(), x3D, kf);
            mp->addObservation(kf, i1);
            mp->addObservation(kf2, i2);
            kf->setMapPoint(i1, mp);
            kf2->setMapPoint(i2, mp);
            mp->computeDistinctiveDescriptor();
            mp->updateNormalAndDepth(levels_);
            map_.addMapPoint(mp);
            recentPoints_.push_back(mp);
            ++created;
        }
    }
    return created;
}

int LocalMapping::searchInNeighbours(const KeyFramePtr& kf) {
    std::vector<KeyFramePtr> targets;
    const uint64_t id = kf->id();
    for (const auto& n : kf->bestCovisibles(static_cast<size_t>(params_.fuseNeighbours))) {
        if (n->isBad() || n->fuseTargetForKf == id) continue;
        targets.push_back(n);
        n->fuseTargetForKf = id;
    }
    const size_t first = targets.size();
    for (size_t i = 0; i < first; ++i)
        for (const auto& n2 : targets[i]->bestCovisibles(static_cast<size_t>(params_.fuseSecondNeighbours))) {
            if (n2->isBad() || n2->fuseTargetForKf == id || n2->id() == id) continue;
            targets.push_back(n2);
            n2->fuseTargetForKf = id;
        }
    int fused = 0;
    const auto own = kf->goodMapPoints();
    for (const auto& t : targets) fused += matching::fuse(t, own, 3.0);

    std::vector<MapPointPtr> candidates;
    for (const auto& t : targets)
        for (const auto& mp : t->mapPoints()) {
            if (!mp || mp->isBad() || mp->fuseCandidateForKf == id) continue;
            mp->fuseCandidateForKf = id;
            candidates.push_back(mp);
        }
    fused += matching::fuse(kf, candidates, 3.0);

    for (const auto& mp : kf->mapPoints())
        if (mp && !mp->isBad()) {
            mp->computeDistinctiveDescriptor();
            mp->updateNormalAndDepth(levels_);
        }
    kf->updateConnections();
    return fused;
}

BaJob LocalMapping::makeBaJob(const KeyFramePtr& kf) const {
    const uint64_t id = kf->id();
    std::vector<KeyFramePtr> local = {kf};
    kf->localBaForKf = id;
    for (const auto& n : kf->covisibles())
        if (!n->isBad() && n->localBaForKf != id) {
            n->localBaForKf = id;
            local.push_back(n);
        }
    std::vector<MapPointPtr> points;
    for (const auto& k : local)
        for (const auto& mp : k->mapPoints())
            if (mp && !mp->isBad() && mp->localBaForKf != id) {
                mp->localBaForKf = id;
                points.push_back(mp);
            }
    std::vector<KeyFramePtr> fixed;
    for (const auto& mp : points)
        for (const auto& [kid, o] : mp->observations())
            if (o.keyframe->localBaForKf != id && o.keyframe->fixedBaForKf != id && !o.keyframe->isBad()) {
                o.keyframe->fixedBaForKf = id;
                fixed.push_back(o.keyframe);
            }
    std::sort(fixed.begin(), fixed.end(), [](const auto& a, const auto& b) { return a->id() < b->id(); });

    BaJob job;
    job.keyFrameId = id;
    job.K = kf->camera().Keigen();
    job.options.iterations = params_.baIterations;
    job.options.refineIterations = params_.baRefineIterations;
    std::map<uint64_t, int> poseIndex;
    auto addPose = [&](const KeyFramePtr& k, bool fixedPose) {
        poseIndex[k->id()] = static_cast<int>(job.poses.size());
        job.poses.push_back({k->pose(), fixedPose});
        job.poseIds.push_back(k->id());
    };
    for (const auto& k : local) addPose(k, k->isOrigin());
    for (const auto& k : fixed) addPose(k, true);
    for (const auto& mp : points) addBaPoint(job, *mp, poseIndex, levels_);
    return job;
}

int LocalMapping::cullKeyFrames(const KeyFramePtr& kf) {
    int culled = 0;
    for (const auto& k : kf->covisibles()) {
        // Keyframes closing a loop stay: the essential graph is anchored on them.
        if (k->isOrigin() || k->isBad() || k == kf || !k->loopEdges().empty()) continue;
        int redundant = 0, total = 0;
        for (int i = 0; i < k->numFeatures(); ++i) {
            const auto& mp = k->mapPoint(i);
            if (!mp || mp->isBad()) continue;
            ++total;
            if (mp->numObservations() <= 3) continue;
            const int level = k->keysUn()[static_cast<size_t>(i)].octave;
            int seen = 0;
            for (const auto& [kid, o] : mp->observations()) {
                if (kid == k->id()) continue;
                if (o.keyframe->keysUn()[static_cast<size_t>(o.index)].octave <= level + 1 && ++seen >= 3) break;
            }
            if (seen >= 3) ++redundant;
        }
        if (total > 0 && redundant > params_.redundantFraction * total) {
            k->setBad();
            ++culled;
        }
    }
    return culled;
}

}  // namespace slam
