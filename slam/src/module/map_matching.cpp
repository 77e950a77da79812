#include "map_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "slam/camera/pinhole_camera.h"
#include "slam/match/descriptor.h"
#include "slam/match/orb_matcher.h"

namespace slam::matching {

namespace {

double radiusByViewingCos(double viewCos) { return viewCos > 0.998 ? 2.5 : 4.0; }

}  // namespace

int searchLocalPoints(Frame& frame, const std::vector<MapPointPtr>& points, double th, float nnRatio) {
    int matches = 0;
    const auto& levels = frame.levels();
    for (const auto& mp : points) {
        if (!mp->track.inView || mp->isBad()) continue;
        const int level = mp->track.level;
        const double r = th * radiusByViewingCos(mp->track.viewCos) * static_cast<double>(levels.scale[static_cast<size_t>(level)]);
        auto cand = frame.grid().featuresInArea(static_cast<float>(mp->track.projX), static_cast<float>(mp->track.projY),
                                                static_cast<float>(r), level - 1, level);
        if (cand.empty()) continue;
        int best = 256, best2 = 256, bestLevel = -1, bestLevel2 = -1, bestIdx = -1;
        for (size_t idx : cand) {
            const int i = static_cast<int>(idx);
            const auto& existing = frame.mapPoints[idx];
            if (existing && existing->numObservations() > 0) continue;
            const int d = descriptorDistance(mp->descriptorData(), frame.descriptor(i));
            const int oct = frame.keysUn()[idx].octave;
            if (d < best) {
                best2 = best; bestLevel2 = bestLevel;
                best = d; bestLevel = oct; bestIdx = i;
            } else if (d < best2) {
                bestLevel2 = oct; best2 = d;
            }
        }
        if (best > kThHigh) continue;
        if (bestLevel == bestLevel2 && static_cast<float>(best) > nnRatio * static_cast<float>(best2)) continue;
        frame.mapPoints[static_cast<size_t>(bestIdx)] = mp;
        ++matches;
    }
    return matches;
}

int searchFromLastFrame(Frame& frame, const Frame& last, double th) {
    int matches = 0;
    RotationHistogram hist;
    const SE3& Tcw = frame.pose();
    const auto& cam = frame.camera();
    const auto& levels = frame.levels();
    for (size_t i = 0; i < last.mapPoints.size(); ++i) {
        const auto& mp = last.mapPoints[i];
        if (!mp || mp->isBad() || last.outlier[i]) continue;
        const Eigen::Vector3d pc = Tcw * mp->position();
        if (pc.z() <= 0) continue;
        const Eigen::Vector2d uv = cam.project(pc);
        if (!cam.inImage(uv)) continue;
        const int lastOct = last.keysUn()[i].octave;
        const double r = th * static_cast<double>(levels.scale[static_cast<size_t>(lastOct)]);
        auto cand = frame.grid().featuresInArea(static_cast<float>(uv.x()), static_cast<float>(uv.y()),
                                                static_cast<float>(r), lastOct - 1, lastOct + 1);
        int best = 256, bestIdx = -1;
        for (size_t idx : cand) {
            const auto& existing = frame.mapPoints[idx];
            if (existing && existing->numObservations() > 0) continue;
            const int d = descriptorDistance(mp->descriptorData(), frame.descriptor(static_cast<int>(idx)));
            if (d < best) { best = d; bestIdx = static_cast<int>(idx); }
        }
        if (best > kThHigh) continue;
        frame.mapPoints[static_cast<size_t>(bestIdx)] = mp;
        ++matches;
        hist.add(last.keysUn()[i].angle - frame.keysUn()[static_cast<size_t>(bestIdx)].angle, bestIdx);
    }
    for (int idx : hist.rejected()) {
        frame.mapPoints[static_cast<size_t>(idx)].reset();
        --matches;
    }
    return matches;
}

int searchFromKeyFrame(Frame& frame, const KeyFrame& kf, double th, int maxDistance) {
    int matches = 0;
    RotationHistogram hist;
    const SE3& Tcw = frame.pose();
    const auto& cam = frame.camera();
    const auto& levels = frame.levels();
    const Eigen::Vector3d Ow = Tcw.centre();
    // Points the frame already holds, so each is matched once (a set, not a
    // scan of every slot per keyframe point).
    std::unordered_set<const MapPoint*> matched;
    for (const auto& fm : frame.mapPoints)
        if (fm) matched.insert(fm.get());
    for (int i = 0; i < kf.numFeatures(); ++i) {
        const auto& mp = kf.mapPoint(i);
        if (!mp || mp->isBad()) continue;
        if (matched.count(mp.get())) continue;
        const Eigen::Vector3d pc = Tcw * mp->position();
        if (pc.z() <= 0) continue;
        const Eigen::Vector2d uv = cam.project(pc);
        if (!cam.inImage(uv)) continue;
        const double dist = (mp->position() - Ow).norm();
        if (dist < mp->minDistance() || dist > mp->maxDistance()) continue;
        const int level = mp->predictLevel(dist, levels);
        const double r = th * static_cast<double>(levels.scale[static_cast<size_t>(level)]);
        auto cand = frame.grid().featuresInArea(static_cast<float>(uv.x()), static_cast<float>(uv.y()),
                                                static_cast<float>(r), level - 1, level + 1);
        int best = 256, bestIdx = -1;
        for (size_t idx : cand) {
            if (frame.mapPoints[idx]) continue;
            const int d = descriptorDistance(mp->descriptorData(), frame.descriptor(static_cast<int>(idx)));
            if (d < best) { best = d; bestIdx = static_cast<int>(idx); }
        }
        if (best > maxDistance) continue;
        frame.mapPoints[static_cast<size_t>(bestIdx)] = mp;
        matched.insert(mp.get());
        ++matches;
        hist.add(kf.keysUn()[static_cast<size_t>(i)].angle - frame.keysUn()[static_cast<size_t>(bestIdx)].angle, bestIdx);
    }
    for (int idx : hist.rejected()) {
        frame.mapPoints[static_cast<size_t>(idx)].reset();
        --matches;
    }
    return matches;
}

int fuse(const KeyFramePtr& kf, const std::vector<MapPointPtr>& points, double th) {
    const SE3& Tcw = kf->pose();
    const auto& cam = kf->camera();
    const auto& levels = kf->levels();
    const Eigen::Vector3d Ow = kf->centre();
    int fused = 0;
    for (const auto& mp : points) {
        if (!mp || mp->isBad() || mp->isObservedBy(*kf)) continue;
        const Eigen::Vector3d P = mp->position();
        const Eigen::Vector3d pc = Tcw * P;
        if (pc.z() < 0.0) continue;
        const Eigen::Vector2d uv = cam.project(pc);
        if (!kf->inImage(uv.x(), uv.y())) continue;
        const Eigen::Vector3d PO = P - Ow;
        const double dist = PO.norm();
        if (dist < mp->minDistance() || dist > mp->maxDistance()) continue;
        if (PO.dot(mp->normal()) < 0.5 * dist) continue;
        const int level = mp->predictLevel(dist, levels);
        const double r = th * static_cast<double>(levels.scale[static_cast<size_t>(level)]);
        auto cand = kf->grid().featuresInArea(static_cast<float>(uv.x()), static_cast<float>(uv.y()), static_cast<float>(r));
        int best = 256, bestIdx = -1;
        for (size_t idx : cand) {
            const auto& kp = kf->keysUn()[idx];
            if (kp.octave < level - 1 || kp.octave > level) continue;
            const double ex = uv.x() - static_cast<double>(kp.pt.x), ey = uv.y() - static_cast<double>(kp.pt.y);
            if ((ex * ex + ey * ey) * static_cast<double>(levels.invSigma2[static_cast<size_t>(kp.octave)]) > 5.99) continue;
            const int d = descriptorDistance(mp->descriptorData(), kf->descriptor(static_cast<int>(idx)));
            if (d < best) { best = d; bestIdx = static_cast<int>(idx); }
        }
        if (best > kThLow) continue;
        const MapPointPtr existing = kf->mapPoint(bestIdx);
        if (existing && !existing->isBad()) {
            if (existing->numObservations() > mp->numObservations()) mp->replaceWith(existing);
            else existing->replaceWith(mp);
        } else {
            mp->addObservation(kf, bestIdx);
            kf->setMapPoint(bestIdx, mp);
        }
        ++fused;
    }
    return fused;
}

std::vector<std::pair<int, int>> searchForTriangulation(const KeyFrame& kf1, const KeyFrame& kf2,
                                                        const Eigen::Matrix3d& F21, const FeatureVector* fv1,
                                                        const FeatureVector* fv2) {
    auto skipOf = [](const KeyFrame& kf) {
        std::vector<char> skip(static_cast<size_t>(kf.numFeatures()), 0);
        for (int i = 0; i < kf.numFeatures(); ++i)
            if (kf.mapPoint(i) && !kf.mapPoint(i)->isBad()) skip[static_cast<size_t>(i)] = 1;
        return skip;
    };
    const auto& levels = kf2.levels();
    std::vector<std::pair<size_t, size_t>> pairs;
    std::optional<std::vector<std::vector<size_t>>> candidates;
    if (fv1 && fv2) {
        // Both sorted by node: a merge.
        candidates.emplace(static_cast<size_t>(kf1.numFeatures()));
        auto a = fv1->begin(), b = fv2->begin();
        while (a != fv1->end() && b != fv2->end()) {
            if (a->node < b->node) {
                ++a;
            } else if (b->node < a->node) {
                ++b;
            } else {
                std::vector<size_t> pool(b->features.begin(), b->features.end());
                for (int i1 : a->features) (*candidates)[static_cast<size_t>(i1)] = pool;
                ++a;
                ++b;
            }
        }
    }
    // The ratio test stays on within a node too: without it KITTI-200 reset
    // its map once during initialisation (measured).
    const TriangulationSearchParams params;
    // The matcher's F maps view-2 points to view-1 lines (x1^T F x2 = 0).
    slam::searchForTriangulation(kf1.keysUn(), kf1.descriptors(), skipOf(kf1), kf2.keysUn(), kf2.descriptors(),
                                 skipOf(kf2), kf2.grid(), F21.transpose(), levels.scale, levels.sigma2, pairs, params,
                                 candidates ? &*candidates : nullptr);
    std::vector<std::pair<int, int>> out;
    out.reserve(pairs.size());
    for (const auto& [a, b] : pairs) out.emplace_back(static_cast<int>(a), static_cast<int>(b));
    return out;
}

int matchFrameToKeyFrame(const Frame& frame, const KeyFrame& kf, float ratio, std::vector<MapPointPtr>& matches) {
    matches.assign(static_cast<size_t>(frame.numFeatures()), nullptr);
    std::vector<int> bestForFeature(static_cast<size_t>(frame.numFeatures()), 256);
    int n = 0;
    RotationHistogram hist;
    for (int k = 0; k < kf.numFeatures(); ++k) {
        const auto& mp = kf.mapPoint(k);
        if (!mp || mp->isBad()) continue;
        int best = 256, best2 = 256, bestIdx = -1;
        for (int i = 0; i < frame.numFeatures(); ++i) {
            const int d = descriptorDistance(kf.descriptor(k), frame.descriptor(i));
            if (d < best) { best2 = best; best = d; bestIdx = i; }
            else if (d < best2) best2 = d;
        }
        if (best > kThLow || static_cast<float>(best) > ratio * static_cast<float>(best2)) continue;
        const size_t b = static_cast<size_t>(bestIdx);
        if (matches[b] && bestForFeature[b] <= best) continue;
        if (!matches[b]) ++n;
        matches[b] = mp;
        bestForFeature[b] = best;
        hist.add(kf.keysUn()[static_cast<size_t>(k)].angle - frame.keysUn()[b].angle, bestIdx);
    }
    for (int idx : hist.rejected())
        if (matches[static_cast<size_t>(idx)]) { matches[static_cast<size_t>(idx)].reset(); --n; }
    return n;
}

}  // namespace slam::matching
