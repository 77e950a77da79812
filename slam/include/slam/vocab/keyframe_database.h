#pragma once
// Keyframe database for place recognition: an inverted index from each word
// to the keyframes whose BoW vector holds it, answering "which keyframes look
// like this image" for loop detection and relocalisation (the ORB-SLAM2
// scheme: keep keyframes sharing at least a fraction of the best shared word
// count, score them, accumulate scores over covisibility groups and return
// the best keyframe of every group close to the best group).
//
// Thread-safe: every method may be called from any thread; an internal mutex
// guards the index. The covisibility callback is called without the mutex
// held, so it may itself use the database. Results are deterministic: sorted
// by group score, then score (both descending), then keyframe id.

#include <cstddef>
#include <functional>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "kpn/result.h"
#include "slam/vocab/bow_vector.h"
#include "slam/vocab/vocabulary.h"

namespace slam {

struct PlaceCandidate {
    int id = -1;              // best keyframe of its covisibility group
    double score = 0.0;       // its own score against the query
    double groupScore = 0.0;  // summed over the candidates in its group
    int sharedWords = 0;      // words it shares with the query
};

struct PlaceQueryParams {
    double minScore = 0.0;             // candidates scoring below are dropped
    double minSharedWordsRatio = 0.8;  // of the largest shared word count
    double minGroupScoreRatio = 0.75;  // of the best group score
};

// Keyframes covisible with `id` (the caller's best few, e.g. 10). Empty
// function: no grouping, groupScore == score.
using CovisiblesFn = std::function<std::vector<int>(int id)>;

class KeyframeDatabase {
public:
    // Borrows the vocabulary, which must outlive the database.
    explicit KeyframeDatabase(const Vocabulary& vocabulary);

    KeyframeDatabase(const KeyframeDatabase&) = delete;
    KeyframeDatabase& operator=(const KeyframeDatabase&) = delete;

    // Errors: id already present, a word id outside the vocabulary (a BoW
    // vector made with another vocabulary).
    kpn::Status add(int id, const BowVector& bow);
    // False when the id is not in the database.
    bool erase(int id);
    void clear();
    std::size_t size() const;
    bool contains(int id) const;

    // Loop detection: never returns (nor groups with) the ids in `excluded`,
    // typically the query keyframe and its covisible neighbours.
    std::vector<PlaceCandidate> loopCandidates(const BowVector& query,
                                               const std::vector<int>& excluded,
                                               const CovisiblesFn& covisibles,
                                               const PlaceQueryParams& params) const;

    // Relocalisation: the same over the whole database.
    std::vector<PlaceCandidate> relocalisationCandidates(const BowVector& query,
                                                         const CovisiblesFn& covisibles,
                                                         const PlaceQueryParams& params) const;

private:
    struct Scored {
        int id;
        int sharedWords;
        double score;
    };

    std::vector<Scored> scoreCandidates(const BowVector& query, const std::vector<int>& excluded,
                                        const PlaceQueryParams& params) const;
    static std::vector<PlaceCandidate> group(const std::vector<Scored>& scored,
                                             const CovisiblesFn& covisibles,
                                             const PlaceQueryParams& params);

    const Vocabulary& vocabulary_;
    mutable std::mutex mutex_;
    std::vector<std::vector<int>> invertedIndex_;   // word -> keyframe ids
    std::unordered_map<int, BowVector> keyframes_;  // id -> its BoW vector
};

}  // namespace slam
