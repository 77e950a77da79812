#include "slam/vocab/keyframe_database.h"

#include <algorithm>
#include <unordered_set>

namespace slam {

KeyframeDatabase::KeyframeDatabase(const Vocabulary& vocabulary)
    : vocabulary_(vocabulary), invertedIndex_(vocabulary.wordCount()) {}

kpn::Status KeyframeDatabase::add(int id, const BowVector& bow) {
    std::lock_guard lock(mutex_);
    if (keyframes_.count(id))
        return kpn::Error("keyframe database: keyframe " + std::to_string(id) +
                          " is already indexed");
    for (const BowEntry& e : bow)
        if (e.word >= invertedIndex_.size())
            return kpn::Error("keyframe database: keyframe " + std::to_string(id) + " holds word " +
                              std::to_string(e.word) + ", outside this vocabulary of " +
                              std::to_string(invertedIndex_.size()) +
                              " words (BoW vector of another vocabulary?)");
    for (const BowEntry& e : bow) invertedIndex_[e.word].push_back(id);
    keyframes_.emplace(id, bow);
    return kpn::Status::success();
}

bool KeyframeDatabase::erase(int id) {
    std::lock_guard lock(mutex_);
    auto it = keyframes_.find(id);
    if (it == keyframes_.end()) return false;
    for (const BowEntry& e : it->second) std::erase(invertedIndex_[e.word], id);
    keyframes_.erase(it);
    return true;
}

void KeyframeDatabase::clear() {
    std::lock_guard lock(mutex_);
    for (auto& ids : invertedIndex_) ids.clear();
    keyframes_.clear();
}

std::size_t KeyframeDatabase::size() const {
    std::lock_guard lock(mutex_);
    return keyframes_.size();
}

bool KeyframeDatabase::contains(int id) const {
    std::lock_guard lock(mutex_);
    return keyframes_.count(id) != 0;
}

std::vector<KeyframeDatabase::Scored> KeyframeDatabase::scoreCandidates(
    const BowVector& query, const std::vector<int>& excluded,
    const PlaceQueryParams& params) const {
    const std::unordered_set<int> skip(excluded.begin(), excluded.end());
    std::lock_guard lock(mutex_);
    std::unordered_map<int, int> shared;
    for (const BowEntry& e : query) {
        if (e.word >= invertedIndex_.size()) continue;  // foreign word: matches nothing
        for (int id : invertedIndex_[e.word])
            if (!skip.count(id)) ++shared[id];
    }
    int maxShared = 0;
    for (const auto& [id, n] : shared) maxShared = std::max(maxShared, n);
    // Scoring is the expensive part, so only keyframes sharing nearly as many
    // words as the best one are scored (ORB-SLAM2's 0.8).
    const double minShared = params.minSharedWordsRatio * maxShared;
    std::vector<Scored> scored;
    for (const auto& [id, n] : shared) {
        if (n < minShared) continue;
        const double s = vocabulary_.score(query, keyframes_.at(id));
        if (s >= params.minScore) scored.push_back({id, n, s});
    }
    std::sort(scored.begin(), scored.end(),
              [](const Scored& a, const Scored& b) { return a.id < b.id; });
    return scored;
}

std::vector<PlaceCandidate> KeyframeDatabase::group(const std::vector<Scored>& scored,
                                                    const CovisiblesFn& covisibles,
                                                    const PlaceQueryParams& params) {
    // `scored` is sorted by id, so lookups are binary searches and every
    // loop below runs in a fixed order.
    auto find = [&](int id) -> const Scored* {
        auto it = std::lower_bound(scored.begin(), scored.end(), id,
                                   [](const Scored& s, int v) { return s.id < v; });
        return it != scored.end() && it->id == id ? &*it : nullptr;
    };
    std::vector<PlaceCandidate> groups;
    groups.reserve(scored.size());
    double bestGroupScore = 0.0;
    for (const Scored& s : scored) {
        PlaceCandidate c{s.id, s.score, s.score, s.sharedWords};
        if (covisibles) {
            std::vector<int> neighbours = covisibles(s.id);
            std::sort(neighbours.begin(), neighbours.end());
            neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
            for (int n : neighbours) {
                const Scored* o = n == s.id ? nullptr : find(n);
                if (!o) continue;
                c.groupScore += o->score;
                if (o->score > c.score || (o->score == c.score && o->id < c.id)) {
                    c.id = o->id;
                    c.score = o->score;
                    c.sharedWords = o->sharedWords;
                }
            }
        }
        bestGroupScore = std::max(bestGroupScore, c.groupScore);
        groups.push_back(c);
    }
    std::sort(groups.begin(), groups.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
        if (a.groupScore != b.groupScore) return a.groupScore > b.groupScore;
        if (a.score != b.score) return a.score > b.score;
        return a.id < b.id;
    });
    const double minGroupScore = params.minGroupScoreRatio * bestGroupScore;
    std::vector<PlaceCandidate> result;
    std::unordered_set<int> taken;
    for (const PlaceCandidate& c : groups) {
        if (c.groupScore < minGroupScore) break;
        // Several groups can share their best keyframe; it is reported once,
        // with its best group.
        if (taken.insert(c.id).second) result.push_back(c);
    }
    return result;
}

std::vector<PlaceCandidate> KeyframeDatabase::loopCandidates(const BowVector& query,
                                                             const std::vector<int>& excluded,
                                                             const CovisiblesFn& covisibles,
                                                             const PlaceQueryParams& params) const {
    return group(scoreCandidates(query, excluded, params), covisibles, params);
}

std::vector<PlaceCandidate> KeyframeDatabase::relocalisationCandidates(
    const BowVector& query, const CovisiblesFn& covisibles, const PlaceQueryParams& params) const {
    return group(scoreCandidates(query, {}, params), covisibles, params);
}

}  // namespace slam
