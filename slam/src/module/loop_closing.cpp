#include "slam/module/loop_closing.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "kpn/log.h"
#include "map_matching.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/match/descriptor.h"
#include "slam/match/match_thresholds.h"
#include "slam/optimize/pose_graph.h"
#include "slam/optimize/sim3_optimizer.h"
#include "slam/solve/sim3_solver.h"

namespace slam {

namespace {

constexpr const char* kLog = "loop";

bool good(const MapPointPtr& p) { return p && !p->isBad(); }

uint64_t mixSeed(uint64_t seed, uint64_t a, uint64_t b) {
    return seed ^ (0x9E3779B97F4A7C15ull * (a + 1)) ^ (0xC2B2AE3D27D4EB4Full * (b + 1));
}

Eigen::Vector2d pixel(const cv::KeyPoint& k) { return {k.pt.x, k.pt.y}; }

// Correspondences between the current keyframe's own points and the loop
// side's points matched to them; `feature` gets each one's feature index.
std::vector<Sim3Correspondence> correspondences(const KeyFrame& kf1, const KeyFrame& kf2,
                                                const std::vector<MapPointPtr>& matches12, std::vector<int>& feature) {
    const auto& sigma2 = kf1.levels().sigma2;
    std::vector<Sim3Correspondence> out;
    feature.clear();
    for (size_t i = 0; i < matches12.size(); ++i) {
        const auto& mp2 = matches12[i];
        const auto& mp1 = kf1.mapPoint(static_cast<int>(i));
        if (!good(mp1) || !good(mp2)) continue;
        const int j = mp2->indexIn(kf2);
        if (j < 0) continue;
        const auto& k1 = kf1.keysUn()[i];
        const auto& k2 = kf2.keysUn()[static_cast<size_t>(j)];
        out.push_back({kf1.pose() * mp1->position(), kf2.pose() * mp2->position(), pixel(k1), pixel(k2),
                       static_cast<double>(sigma2[static_cast<size_t>(k1.octave)]),
                       static_cast<double>(sigma2[static_cast<size_t>(k2.octave)])});
        feature.push_back(static_cast<int>(i));
    }
    return out;
}

// Best feature of `kf` for a descriptor around a projected pixel: octaves
// [minLevel, maxLevel], skipping taken ones; -1 when none is within maxDistance.
int bestInWindow(const KeyFrame& kf, const Eigen::Vector2d& uv, double radius, int minLevel, int maxLevel,
                 const uint8_t* descriptor, int maxDistance, const std::vector<char>& taken) {
    int best = 256, bestIdx = -1;
    for (size_t idx : kf.grid().featuresInArea(static_cast<float>(uv.x()), static_cast<float>(uv.y()),
                                               static_cast<float>(radius), minLevel, maxLevel)) {
        if (!taken.empty() && taken[idx]) continue;
        const int d = descriptorDistance(descriptor, kf.descriptor(static_cast<int>(idx)));
        if (d < best) {
            best = d;
            bestIdx = static_cast<int>(idx);
        }
    }
    return best <= maxDistance ? bestIdx : -1;
}

// Where a point seen in camera coordinates `pc` (scaled to the keyframe's
// map) falls in `kf`, or -1; the search window grows with the predicted level.
int projectAndSearch(const KeyFrame& kf, const MapPoint& mp, const Eigen::Vector3d& pc, double th,
                     const std::vector<char>& taken) {
    if (pc.z() <= 0) return -1;
    const Eigen::Vector2d uv = kf.camera().project(pc);
    if (!kf.inImage(uv.x(), uv.y())) return -1;
    const double dist = pc.norm();
    if (dist < mp.minDistance() || dist > mp.maxDistance()) return -1;
    const int level = mp.predictLevel(dist, kf.levels());
    const double r = th * static_cast<double>(kf.levels().scale[static_cast<size_t>(level)]);
    return bestInWindow(kf, uv, r, level - 1, level + 1, mp.descriptorData(), TH_HIGH, taken);
}

}  // namespace

LoopClosing::LoopClosing(Map& map, PlaceRecognition& places, const ScaleLevels& levels, LoopClosingParams params)
    : map_(map), places_(places), levels_(levels), params_(params) {}

void LoopClosing::reset() {
    groups_.clear();
    anyLoop_ = false;
    lastLoopKeyFrame_ = 0;
}

std::optional<LoopCandidate> LoopClosing::detect(const KeyFramePtr& kf) {
    if (!params_.enabled || kf->isBad()) return std::nullopt;
    if (map_.numKeyFrames() < static_cast<size_t>(params_.minKeyFrames)) return std::nullopt;
    if (anyLoop_ && kf->id() < lastLoopKeyFrame_ + static_cast<uint64_t>(params_.keyFramesAfterLoop))
        return std::nullopt;
    const auto candidates = consistentCandidates(kf);
    if (candidates.empty()) return std::nullopt;
    return computeSim3(kf, candidates);
}

std::vector<KeyFramePtr> LoopClosing::consistentCandidates(const KeyFramePtr& kf) {
    // A loop must look more like the current keyframe than its own
    // neighbours do.
    double minScore = 1.0;
    for (const auto& c : kf->covisibles())
        if (!c->isBad()) minScore = std::min(minScore, places_.score(*kf, *c));
    const auto candidates = places_.loopCandidates(*kf, minScore);
    if (candidates.empty()) {
        groups_.clear();
        return {};
    }
    std::vector<KeyFramePtr> enough;
    std::vector<std::pair<std::set<uint64_t>, int>> next;
    std::vector<char> updated(groups_.size(), 0);
    for (const auto& cand : candidates) {
        std::set<uint64_t> group{cand->id()};
        for (const auto& c : cand->covisibles()) group.insert(c->id());
        bool consistentWithSome = false, counted = false;
        for (size_t g = 0; g < groups_.size(); ++g) {
            const auto& prev = groups_[g].first;
            if (std::none_of(group.begin(), group.end(), [&](uint64_t id) { return prev.count(id) > 0; })) continue;
            consistentWithSome = true;
            const int consistency = groups_[g].second + 1;
            if (!updated[g]) {
                next.emplace_back(group, consistency);
                updated[g] = 1;
            }
            if (consistency >= params_.consistency && !counted) {
                enough.push_back(cand);
                counted = true;
            }
        }
        if (!consistentWithSome) next.emplace_back(group, 0);
    }
    groups_ = std::move(next);
    return enough;
}

std::optional<LoopCandidate> LoopClosing::computeSim3(const KeyFramePtr& kf,
                                                      const std::vector<KeyFramePtr>& candidates) {
    const Eigen::Matrix3d K = kf->camera().Keigen();
    struct Trial {
        KeyFramePtr kf;
        std::vector<MapPointPtr> matches;
        std::vector<int> feature;
        std::unique_ptr<Sim3Solver> solver;
    };
    std::vector<Trial> trials;
    for (const auto& cand : candidates) {
        Trial t{cand, {}, {}, nullptr};
        if (places_.matchKeyFrames(*kf, *cand, t.matches, 0.75) < params_.minBowMatches) continue;
        auto corr = correspondences(*kf, *cand, t.matches, t.feature);
        if (static_cast<int>(corr.size()) < params_.minBowMatches) continue;
        Sim3SolverParams sp;
        sp.minInliers = params_.minSim3Inliers;
        sp.maxIterations = 300;
        sp.seed = mixSeed(params_.seed, kf->id(), cand->id());
        t.solver = std::make_unique<Sim3Solver>(std::move(corr), K, K, sp);
        trials.push_back(std::move(t));
    }
    // A few RANSAC iterations per candidate in turn, until one succeeds.
    for (bool anyLeft = true; anyLeft;) {
        anyLeft = false;
        for (auto& t : trials) {
            if (!t.solver || t.solver->exhausted()) continue;
            anyLeft = true;
            auto est = t.solver->iterate(5);
            if (!est) continue;
            t.solver.reset();  // this candidate is decided now, either way
            std::vector<MapPointPtr> matches(static_cast<size_t>(kf->numFeatures()));
            for (size_t k = 0; k < t.feature.size(); ++k)
                if (est->inliers[k]) matches[static_cast<size_t>(t.feature[k])] = t.matches[static_cast<size_t>(t.feature[k])];
            Sim3 S12 = est->S12;
            searchBySim3(*kf, *t.kf, matches, S12, 7.5);
            std::vector<int> feature;
            const auto corr = correspondences(*kf, *t.kf, matches, feature);
            std::vector<char> outlier;
            Sim3OptimizeOptions oo;
            oo.chi2 = 10.0;
            const int inliers = optimizeSim3(S12, corr, K, K, outlier, oo);
            if (inliers < params_.minSim3Inliers) continue;

            LoopCandidate loop;
            loop.current = kf;
            loop.loop = t.kf;
            loop.S12 = S12;
            loop.Scw = S12 * Sim3(t.kf->pose());
            loop.matched.assign(static_cast<size_t>(kf->numFeatures()), nullptr);
            for (size_t k = 0; k < feature.size(); ++k)
                if (!outlier[k]) loop.matched[static_cast<size_t>(feature[k])] = matches[static_cast<size_t>(feature[k])];
            std::vector<KeyFramePtr> group = t.kf->covisibles();
            group.push_back(t.kf);
            std::unordered_set<const MapPoint*> seen;
            for (const auto& g : group) {
                if (g->isBad()) continue;
                for (const auto& mp : g->mapPoints())
                    if (good(mp) && seen.insert(mp.get()).second) loop.loopPoints.push_back(mp);
            }
            searchByProjection(*kf, loop.Scw, loop.loopPoints, loop.matched, 10.0);
            loop.matches = static_cast<int>(std::count_if(loop.matched.begin(), loop.matched.end(),
                                                          [](const MapPointPtr& p) { return p != nullptr; }));
            KPN_LOG_DEBUG(kLog) << "keyframe " << kf->id() << ": candidate " << t.kf->id() << ", " << inliers
                                << " Sim3 inliers, " << loop.matches << " loop matches";
            if (loop.matches >= params_.minLoopMatches) return loop;
            return std::nullopt;
        }
    }
    return std::nullopt;
}

int LoopClosing::searchBySim3(const KeyFrame& kf1, const KeyFrame& kf2, std::vector<MapPointPtr>& matches12,
                              const Sim3& S12, double th) const {
    const Sim3 S21 = S12.inverse();
    const SE3& T1w = kf1.pose();
    const SE3& T2w = kf2.pose();
    const size_t n1 = static_cast<size_t>(kf1.numFeatures()), n2 = static_cast<size_t>(kf2.numFeatures());
    // Features already matched on either side are left alone.
    std::vector<char> taken1(n1, 0), taken2(n2, 0);
    for (size_t i = 0; i < n1; ++i) {
        if (!matches12[i]) continue;
        taken1[i] = 1;
        const int j = matches12[i]->indexIn(kf2);
        if (j >= 0) taken2[static_cast<size_t>(j)] = 1;
    }
    std::vector<int> match12(n1, -1), match21(n2, -1);
    for (size_t i = 0; i < n1; ++i) {
        const auto& mp = kf1.mapPoint(static_cast<int>(i));
        if (taken1[i] || !good(mp)) continue;
        match12[i] = projectAndSearch(kf2, *mp, S21 * (T1w * mp->position()), th, {});
    }
    for (size_t j = 0; j < n2; ++j) {
        const auto& mp = kf2.mapPoint(static_cast<int>(j));
        if (taken2[j] || !good(mp)) continue;
        match21[j] = projectAndSearch(kf1, *mp, S12 * (T2w * mp->position()), th, {});
    }
    int found = 0;
    for (size_t i = 0; i < n1; ++i) {
        const int j = match12[i];
        if (j < 0 || match21[static_cast<size_t>(j)] != static_cast<int>(i)) continue;
        const auto& mp2 = kf2.mapPoint(j);
        if (!good(mp2)) continue;
        matches12[i] = mp2;
        ++found;
    }
    return found;
}

int LoopClosing::searchByProjection(const KeyFrame& kf, const Sim3& Scw, const std::vector<MapPointPtr>& points,
                                    std::vector<MapPointPtr>& matched, double th) const {
    const SE3 Tcw = Scw.toSE3();
    const Eigen::Vector3d Ow = Tcw.centre();
    std::unordered_set<const MapPoint*> already;
    std::vector<char> taken(matched.size(), 0);
    for (size_t i = 0; i < matched.size(); ++i)
        if (matched[i]) {
            already.insert(matched[i].get());
            taken[i] = 1;
        }
    int found = 0;
    for (const auto& mp : points) {
        if (!good(mp) || already.count(mp.get())) continue;
        const Eigen::Vector3d pc = Tcw * mp->position();
        if (pc.z() <= 0) continue;
        const Eigen::Vector2d uv = kf.camera().project(pc);
        if (!kf.inImage(uv.x(), uv.y())) continue;
        const Eigen::Vector3d PO = mp->position() - Ow;
        const double dist = PO.norm();
        if (dist < mp->minDistance() || dist > mp->maxDistance()) continue;
        if (PO.dot(mp->normal()) < 0.5 * dist) continue;
        const int level = mp->predictLevel(dist, levels_);
        const double r = th * static_cast<double>(levels_.scale[static_cast<size_t>(level)]);
        const int idx = bestInWindow(kf, uv, r, level - 1, level, mp->descriptorData(), TH_LOW, taken);
        if (idx < 0) continue;
        matched[static_cast<size_t>(idx)] = mp;
        taken[static_cast<size_t>(idx)] = 1;
        already.insert(mp.get());
        ++found;
    }
    return found;
}

LoopReport LoopClosing::correct(const LoopCandidate& loop) {
    const KeyFramePtr& kf = loop.current;
    LoopReport report;
    report.currentKeyFrame = kf->id();
    report.loopKeyFrame = loop.loop->id();
    report.matches = loop.matches;
    report.scale = loop.S12.scale();
    const Eigen::Vector3d oldCentre = kf->centre();

    // 1. The current keyframe and its neighbours move rigidly with it.
    kf->updateConnections();
    std::vector<KeyFramePtr> connected{kf};
    for (const auto& c : kf->covisibles())
        if (!c->isBad()) connected.push_back(c);
    std::map<uint64_t, Sim3> corrected, uncorrected;
    const SE3 Twc = kf->pose().inverse();
    for (const auto& k : connected) {
        corrected[k->id()] = k == kf ? loop.Scw : Sim3(k->pose() * Twc) * loop.Scw;
        uncorrected[k->id()] = Sim3(k->pose());
    }
    std::unordered_map<const MapPoint*, uint64_t> movedWith;
    for (const auto& k : connected) {
        const Sim3 Swi = corrected[k->id()].inverse();
        const Sim3& Siw = uncorrected[k->id()];
        for (const auto& mp : k->mapPoints()) {
            if (!good(mp) || movedWith.count(mp.get())) continue;
            mp->setPosition(Swi * (Siw * mp->position()));
            movedWith[mp.get()] = k->id();
        }
    }
    for (const auto& k : connected) k->setPose(corrected[k->id()].toSE3());
    report.correctedKeyFrames = static_cast<int>(connected.size());
    report.drift = (kf->centre() - oldCentre).norm();

    // 2. Fuse: the loop side's points replace the current ones they match,
    // then the loop's points are projected into every corrected keyframe.
    for (size_t i = 0; i < loop.matched.size(); ++i) {
        const auto& loopMp = loop.matched[i];
        if (!good(loopMp)) continue;
        const MapPointPtr current = kf->mapPoint(static_cast<int>(i));
        if (good(current)) {
            if (current != loopMp) current->replaceWith(loopMp);
        } else if (!loopMp->isObservedBy(*kf)) {
            kf->setMapPoint(static_cast<int>(i), loopMp);
            loopMp->addObservation(kf, static_cast<int>(i));
            loopMp->computeDistinctiveDescriptor();
        }
        ++report.fusedPoints;
    }
    for (const auto& k : connected)
        if (!k->isBad()) report.fusedPoints += matching::fuse(k, loop.loopPoints, 4.0);

    // 3. The links the loop created, beyond the neighbourhood that existed.
    std::set<uint64_t> connectedIds;
    for (const auto& k : connected) connectedIds.insert(k->id());
    std::map<uint64_t, std::set<uint64_t>> loopLinks;
    for (const auto& k : connected) {
        std::set<uint64_t> before;
        for (const auto& c : k->covisibles()) before.insert(c->id());
        k->updateConnections();
        for (const auto& c : k->covisibles())
            if (!before.count(c->id()) && !connectedIds.count(c->id())) loopLinks[k->id()].insert(c->id());
    }

    // 4. Spread the correction along the loop: the essential graph over
    // Sim(3), the loop keyframe held fixed.
    std::vector<KeyFramePtr> kfs;
    std::unordered_map<uint64_t, int> index;
    for (const auto& [id, k] : map_.keyframes())
        if (!k->isBad()) {
            index[id] = static_cast<int>(kfs.size());
            kfs.push_back(k);
        }
    std::vector<PoseGraphNode> nodes(kfs.size());
    std::vector<Sim3> initial(kfs.size());
    for (size_t n = 0; n < kfs.size(); ++n) {
        auto it = corrected.find(kfs[n]->id());
        initial[n] = it != corrected.end() ? it->second : Sim3(kfs[n]->pose());
        nodes[n] = {initial[n], kfs[n] == loop.loop};
    }
    // Edges other than the new loop links measure the map before the
    // correction, so the drift is spread instead of kept.
    auto measured = [&](const KeyFrame& k) {
        auto it = uncorrected.find(k.id());
        return it != uncorrected.end() ? it->second : initial[static_cast<size_t>(index.at(k.id()))];
    };
    std::vector<PoseGraphEdge> edges;
    std::set<std::pair<int, int>> inserted;
    auto addEdge = [&](int i, int j, const Sim3& Sjw, const Sim3& Swi) {
        edges.push_back({i, j, Sjw * Swi, 1.0});
        inserted.insert(std::minmax(i, j));
    };
    for (const auto& [id, links] : loopLinks) {
        if (!index.count(id)) continue;
        const int i = index[id];
        for (uint64_t lid : links) {
            if (!index.count(lid)) continue;
            const int j = index[lid];
            const bool theLoop = id == kf->id() && lid == loop.loop->id();
            if (!theLoop && kfs[static_cast<size_t>(i)]->weight(*kfs[static_cast<size_t>(j)]) < params_.essentialMinWeight)
                continue;
            if (i == j) continue;
            addEdge(i, j, initial[static_cast<size_t>(j)], initial[static_cast<size_t>(i)].inverse());
        }
    }
    for (size_t n = 0; n < kfs.size(); ++n) {
        const KeyFrame& k = *kfs[n];
        const int i = static_cast<int>(n);
        const Sim3 Swi = measured(k).inverse();
        const KeyFramePtr& parent = k.parent();
        if (parent && !parent->isBad() && index.count(parent->id()))
            addEdge(i, index[parent->id()], measured(*parent), Swi);
        for (const auto& [lid, l] : k.loopEdges())
            if (lid < k.id() && !l->isBad() && index.count(lid)) addEdge(i, index[lid], measured(*l), Swi);
        for (const auto& c : k.covisibles()) {
            if (k.weight(*c) < params_.essentialMinWeight) break;  // ordered by weight
            if (c->isBad() || c->id() >= k.id() || !index.count(c->id())) continue;
            if (c == parent || k.children().count(c->id()) || k.loopEdges().count(c->id())) continue;
            const int j = index[c->id()];
            if (inserted.count(std::minmax(i, j))) continue;
            addEdge(i, j, measured(*c), Swi);
        }
    }
    optimizePoseGraph(nodes, edges, params_.poseGraphIterations);
    report.graphKeyFrames = static_cast<int>(nodes.size());
    report.graphEdges = static_cast<int>(edges.size());

    for (size_t n = 0; n < kfs.size(); ++n) kfs[n]->setPose(nodes[n].Scw.toSE3());
    // Each point follows the keyframe that placed it.
    for (const auto& [id, mp] : map_.mapPoints()) {
        if (!good(mp)) continue;
        int r = -1;
        if (auto it = movedWith.find(mp.get()); it != movedWith.end() && index.count(it->second)) r = index[it->second];
        if (r < 0 && mp->referenceKeyFrame() && index.count(mp->referenceKeyFrame()->id()))
            r = index[mp->referenceKeyFrame()->id()];
        if (r < 0)
            for (const auto& [kid, o] : mp->observations())
                if (index.count(kid)) {
                    r = index[kid];
                    break;
                }
        if (r < 0) continue;
        const size_t rr = static_cast<size_t>(r);
        mp->setPosition(nodes[rr].Scw.inverse() * (initial[rr] * mp->position()));
        mp->updateNormalAndDepth(levels_);
    }

    kf->addLoopEdge(loop.loop);
    loop.loop->addLoopEdge(kf);
    lastLoopKeyFrame_ = kf->id();
    anyLoop_ = true;
    ++loopsClosed_;
    KPN_LOG_INFO(kLog) << "keyframe " << kf->id() << ": loop closed with keyframe " << loop.loop->id() << " ("
                       << loop.matches << " matches, scale " << report.scale << ", moved " << report.drift << ")";
    return report;
}

}  // namespace slam
