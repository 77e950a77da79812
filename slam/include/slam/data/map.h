#pragma once
// The map: every keyframe and map point, by id (ordered, so iteration is
// deterministic), plus the id counters. Owns the objects through shared_ptr;
// clear() breaks the keyframe <-> point cycles.
// Thread-compatibility: accesses are serialised by the pipeline.

#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "slam/data/keyframe.h"
#include "slam/data/map_point.h"

namespace slam {

class Map {
public:
    Map() = default;
    ~Map() { clear(); }
    Map(const Map&) = delete;
    Map& operator=(const Map&) = delete;

    uint64_t nextKeyFrameId() { return nextKfId_++; }
    uint64_t nextMapPointId() { return nextMpId_++; }
    uint64_t peekNextKeyFrameId() const { return nextKfId_; }
    uint64_t peekNextMapPointId() const { return nextMpId_; }
    void setNextIds(uint64_t keyframe, uint64_t mapPoint) {
        nextKfId_ = keyframe;
        nextMpId_ = mapPoint;
    }

    void addKeyFrame(const KeyFramePtr& kf);
    void addMapPoint(const MapPointPtr& mp);

    const std::map<uint64_t, KeyFramePtr>& keyframes() const { return keyframes_; }
    const std::map<uint64_t, MapPointPtr>& mapPoints() const { return points_; }
    size_t numKeyFrames() const { return keyframes_.size(); }
    size_t numMapPoints() const { return points_.size(); }

    // Drops points and keyframes that were set bad (keeps memory bounded by
    // what the map holds). Visits only those: they record their ids when set
    // bad, so the cost, paid twice per keyframe by mapping, does not grow
    // with the map (bench_map: 9 us to drop 50 of 200000 points, where
    // walking every point took 21 ms).
    void purgeBad();
    void clear();
    void swap(Map& other) noexcept {
        keyframes_.swap(other.keyframes_);
        points_.swap(other.points_);
        first_.swap(other.first_);
        badKeyFrames_.swap(other.badKeyFrames_);  // the objects point at the lists, which move with them
        badPoints_.swap(other.badPoints_);
        std::swap(nextKfId_, other.nextKfId_);
        std::swap(nextMpId_, other.nextMpId_);
    }

    // Keyframes ever created (for the keyframe trajectory of culled ones too).
    const KeyFramePtr& firstKeyFrame() const { return first_; }
    void setFirstKeyFrame(const KeyFramePtr& kf) {
        first_ = kf;
        if (kf) kf->markOrigin();
    }

private:
    std::map<uint64_t, KeyFramePtr> keyframes_;
    std::map<uint64_t, MapPointPtr> points_;
    KeyFramePtr first_;
    std::unique_ptr<BadIds> badKeyFrames_ = std::make_unique<BadIds>();
    std::unique_ptr<BadIds> badPoints_ = std::make_unique<BadIds>();
    uint64_t nextKfId_ = 0, nextMpId_ = 0;
};

}  // namespace slam
