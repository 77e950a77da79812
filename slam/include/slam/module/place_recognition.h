#pragma once
// Place recognition over the map's keyframes: each keyframe's bag-of-words
// and feature vectors (computed once, when it enters the map), a keyframe
// database queried for relocalisation and loop candidates, and BoW-guided
// matching of a frame or keyframe against a keyframe's map points.
//
// Bound to the pipeline's sequential part, like tracking and local mapping
// (the database itself is thread-safe, the per-keyframe vectors are not).
// Keyframes culled from the map are dropped lazily, at the next query, so
// the modules that cull need not know about this one.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "slam/data/frame.h"
#include "slam/data/keyframe.h"
#include "slam/data/map.h"
#include "slam/vocab/bow_matcher.h"
#include "slam/vocab/keyframe_database.h"
#include "slam/vocab/vocabulary.h"

namespace slam {

struct BowDescription {
    BowVector bow;
    FeatureVector features;
};

class PlaceRecognition {
public:
    // Borrows the map and the vocabulary, which must outlive this object.
    PlaceRecognition(const Map& map, const Vocabulary& vocabulary);

    const Vocabulary& vocabulary() const { return vocabulary_; }

    // Describes an image's descriptors; feature vectors group them by their
    // node at level 2 of the tree, as ORB-SLAM2 does (docs/vocabulary.md).
    BowDescription describe(const cv::Mat& descriptors) const;

    // Adds a keyframe that entered the map (idempotent).
    void add(const KeyFrame& kf);
    // Indexes every keyframe of the map that is not indexed yet (map loaded).
    void addAll();
    void clear();
    const BowDescription* find(uint64_t keyFrameId) const;
    size_t size() const { return described_.size(); }

    // Keyframes that may show the place `query` shows, best first; only
    // keyframes still in the map.
    std::vector<KeyFramePtr> relocalisationCandidates(const BowVector& query);
    // Loop candidates for `kf`: excluding it and its covisible keyframes,
    // scoring at least minScore.
    std::vector<KeyFramePtr> loopCandidates(const KeyFrame& kf, double minScore);
    // Similarity of two indexed keyframes (0 when either is not indexed).
    double score(const KeyFrame& a, const KeyFrame& b) const;

    // BoW-guided matches of the described image against `kf`'s good map
    // points: out[i] = the point matched to feature i of the image, or null.
    // Returns the number of matches.
    int matchToKeyFrame(const BowDescription& image, const cv::Mat& descriptors,
                        const std::vector<cv::KeyPoint>& keys, const KeyFrame& kf,
                        std::vector<MapPointPtr>& out, double ratio) const;

    // Both keyframes indexed: out[i] = b's good point matched to a's feature
    // i, for features of a that hold a good point themselves.
    int matchKeyFrames(const KeyFrame& a, const KeyFrame& b, std::vector<MapPointPtr>& out, double ratio) const;

private:
    void dropCulled();
    KeyFramePtr lookup(int id) const;
    CovisiblesFn covisibles() const;

    const Map& map_;
    const Vocabulary& vocabulary_;
    KeyframeDatabase database_;
    std::unordered_map<uint64_t, BowDescription> described_;
};

}  // namespace slam
