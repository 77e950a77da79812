#include "slam/module/global_bundle_adjustment.h"

#include <map>
#include <unordered_map>
#include <utility>

#include "slam/camera/pinhole_camera.h"
#include "slam/data/keyframe.h"
#include "slam/data/map_point.h"

namespace slam {

BaJob makeGlobalBaJob(const Map& map, const ScaleLevels& levels, uint64_t keyFrameId, uint64_t applyAtFrame,
                      const GlobalBaParams& params) {
    BaJob job;
    job.keyFrameId = keyFrameId;
    job.global = true;
    job.applyAtFrame = applyAtFrame;
    job.options.iterations = params.iterations;
    job.options.refineIterations = 0;
    job.options.removeOutliers = false;

    std::map<uint64_t, int> poseIndex;
    for (const auto& [id, kf] : map.keyframes()) {
        if (kf->isBad()) continue;
        if (job.poses.empty()) job.K = kf->camera().Keigen();
        // The oldest keyframe anchors the gauge (position, rotation, scale
        // are fixed by it and the points).
        poseIndex[id] = static_cast<int>(job.poses.size());
        job.poses.push_back({kf->pose(), job.poses.empty()});
        job.poseIds.push_back(id);
    }
    if (job.poses.size() < 2) return BaJob{};

    for (const auto& [id, mp] : map.mapPoints())
        if (!mp->isBad()) addBaPoint(job, *mp, poseIndex, levels);
    return job;
}

GlobalBaMerge applyGlobalBa(Map& map, const ScaleLevels& levels, const BaJob& job, const BaSolution& sol) {
    GlobalBaMerge merge;
    const auto& kfs = map.keyframes();
    // Each keyframe moved: its pose before and after.
    std::unordered_map<uint64_t, std::pair<SE3, SE3>> moved;
    for (size_t i = 0; i < job.poses.size() && i < sol.poses.size(); ++i) {
        auto it = kfs.find(job.poseIds[i]);
        if (it == kfs.end() || it->second->isBad()) continue;
        const KeyFramePtr& kf = it->second;
        const SE3 before = kf->pose();
        const SE3 after = job.poses[i].fixed ? before : sol.poses[i].Tcw;
        kf->setPose(after);
        moved.emplace(kf->id(), std::make_pair(before, after));
        merge.adjustedKeyFrames += job.poses[i].fixed ? 0 : 1;
    }
    // Keyframes created since the copy follow their parent: the pose
    // relative to it is kept. Parents come first in id order almost always;
    // the repeat covers one re-parented to a younger keyframe by culling.
    for (bool progress = true; progress;) {
        progress = false;
        for (const auto& [id, kf] : kfs) {
            if (kf->isBad() || moved.count(id) || !kf->parent()) continue;
            auto p = moved.find(kf->parent()->id());
            if (p == moved.end()) continue;
            const SE3 before = kf->pose();
            const SE3 after = before * p->second.first.inverse() * p->second.second;
            kf->setPose(after);
            moved.emplace(id, std::make_pair(before, after));
            ++merge.propagatedKeyFrames;
            progress = true;
        }
    }

    std::unordered_map<uint64_t, size_t> inJob;
    inJob.reserve(job.pointIds.size());
    for (size_t i = 0; i < job.pointIds.size() && i < sol.points.size(); ++i) inJob.emplace(job.pointIds[i], i);
    for (const auto& [id, mp] : map.mapPoints()) {
        if (mp->isBad()) continue;
        if (auto it = inJob.find(id); it != inJob.end()) {
            mp->setPosition(sol.points[it->second].Xw);
            ++merge.adjustedPoints;
        } else {
            // Through the reference keyframe, else any keyframe observing it.
            const std::pair<SE3, SE3>* m = nullptr;
            if (const auto& ref = mp->referenceKeyFrame(); ref)
                if (auto r = moved.find(ref->id()); r != moved.end()) m = &r->second;
            for (auto o = mp->observations().begin(); !m && o != mp->observations().end(); ++o)
                if (auto r = moved.find(o->first); r != moved.end()) m = &r->second;
            if (!m) continue;
            mp->setPosition(m->second.inverse() * (m->first * mp->position()));
            ++merge.propagatedPoints;
        }
        mp->updateNormalAndDepth(levels);
    }
    return merge;
}

}  // namespace slam
