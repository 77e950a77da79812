#include "slam/module/global_bundle_adjustment.h"

#include <algorithm>
#include <cmath>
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
    job.options.refineIterations = params.refineIterations;
    job.options.removeOutliers = params.refineIterations > 0;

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

uint64_t globalBaLagFrames(size_t observations, double fps, int minFrames, double observationsPerSecond) {
    const uint64_t least = static_cast<uint64_t>(std::max(1, minFrames));
    if (!(observationsPerSecond > 0.0) || !(fps > 0.0)) return least;
    const double frames = std::ceil(static_cast<double>(observations) * fps / observationsPerSecond);
    return frames < static_cast<double>(least) ? least : static_cast<uint64_t>(frames);
}

GlobalBaMerge applyGlobalBa(Map& map, const ScaleLevels& levels, const BaJob& job, const BaSolution& sol) {
    GlobalBaMerge merge;
    merge.outliers = eraseOutlierObservations(map, job, sol);
    const auto& kfs = map.keyframes();
    // Each keyframe moved: its pose before and after.
    MovedKeyFrames moved;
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
    std::unordered_map<uint64_t, size_t> inJob;
    inJob.reserve(job.pointIds.size());
    for (size_t i = 0; i < job.pointIds.size() && i < sol.points.size(); ++i) inJob.emplace(job.pointIds[i], i);
    for (const auto& [id, i] : inJob) {
        auto it = map.mapPoints().find(id);
        if (it == map.mapPoints().end() || it->second->isBad()) continue;
        it->second->setPosition(sol.points[i].Xw);
        it->second->updateNormalAndDepth(levels);
        ++merge.adjustedPoints;
    }
    // Keyframes created since the copy follow their parent, points the job
    // did not hold their reference keyframe.
    const Propagated p =
        propagateCorrections(map, levels, moved, 0, 0, [&](uint64_t id) { return inJob.count(id) > 0; });
    merge.propagatedKeyFrames = p.keyFrames;
    merge.propagatedPoints = p.points;
    map.purgeBad();  // points left with two views or fewer by the outliers
    return merge;
}

}  // namespace slam
