#pragma once
// A 3D landmark: position, representative descriptor, viewing direction and
// scale-invariance distances, and the keyframes that observe it.
//
// Thread-compatibility: not internally synchronised. The pipeline serialises
// every access to map objects (docs/determinism.md): tracking and mapping
// never touch the map at the same time, which is also what makes results
// independent of thread timing.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace slam {

class KeyFrame;
class MapPoint;
struct ScaleLevels;
using KeyFramePtr = std::shared_ptr<KeyFrame>;
using MapPointPtr = std::shared_ptr<MapPoint>;

// Where an object in a map records its id when it is set bad, so that
// Map::purgeBad() visits only those (Map owns the lists).
using BadIds = std::vector<uint64_t>;

class MapPoint {
public:
    MapPoint(uint64_t id, const Eigen::Vector3d& position, const KeyFramePtr& reference);

    uint64_t id() const { return id_; }
    const Eigen::Vector3d& position() const { return position_; }
    void setPosition(const Eigen::Vector3d& p) { position_ = p; }
    const Eigen::Vector3d& normal() const { return normal_; }
    // The 32-byte ORB descriptor (computeDistinctiveDescriptor()).
    const uint8_t* descriptorData() const { return descriptor_.data(); }

    // Observations ordered by keyframe id, so iteration is deterministic:
    // (keyframe id, observation) pairs in a sorted vector. A point has a
    // handful of views; as a std::map each cost a heap node of 80 bytes.
    struct Observation {
        KeyFramePtr keyframe;
        int index;
    };
    using Observations = std::vector<std::pair<uint64_t, Observation>>;
    const Observations& observations() const { return observations_; }
    int numObservations() const { return static_cast<int>(observations_.size()); }
    void addObservation(const KeyFramePtr& kf, int index);
    // Returns true when the point lost so many views that it was set bad.
    bool eraseObservation(const KeyFrame& kf);
    int indexIn(const KeyFrame& kf) const;
    bool isObservedBy(const KeyFrame& kf) const;

    const KeyFramePtr& referenceKeyFrame() const { return reference_; }
    uint64_t firstKeyFrameId() const { return firstKfId_; }

    bool isBad() const { return bad_; }
    // Detaches the point from every keyframe (breaks the ownership cycle).
    void setBad();
    // Moves all observations to `other` and sets this point bad.
    void replaceWith(const MapPointPtr& other);
    const MapPointPtr& replacement() const { return replacedBy_; }
    // The map's business (Map::addMapPoint): null, when in no map, records nothing.
    void setBadIds(BadIds* ids) { badIds_ = ids; }

    void increaseVisible(int n = 1) { visible_ += n; }
    void increaseFound(int n = 1) { found_ += n; }
    int visible() const { return visible_; }
    // Map files restore the counters and the creating keyframe.
    void restore(int visible, int found, uint64_t firstKfId) {
        visible_ = visible;
        found_ = found;
        firstKfId_ = firstKfId;
    }
    int found() const { return found_; }
    float foundRatio() const { return visible_ > 0 ? static_cast<float>(found_) / static_cast<float>(visible_) : 0.f; }

    // Chooses the observation descriptor with the least median distance to the others.
    void computeDistinctiveDescriptor();
    // Mean viewing direction and [min, max] distance at which the point stays
    // observable (from the reference keyframe's pyramid level).
    void updateNormalAndDepth(const ScaleLevels& levels);
    double minDistance() const { return 0.8 * minDistance_; }
    double maxDistance() const { return 1.2 * maxDistance_; }
    int predictLevel(double dist, const ScaleLevels& levels) const;

    // Per-frame scratch owned by tracking (which frame last projected it, where).
    struct TrackScratch {
        bool inView = false;
        double projX = 0, projY = 0, viewCos = 0;
        int level = 0;
        uint64_t lastFrameSeen = UINT64_MAX;
        uint64_t localForFrame = UINT64_MAX;
    };
    TrackScratch track;
    // Per-keyframe scratch owned by mapping.
    uint64_t fuseCandidateForKf = UINT64_MAX;
    uint64_t localBaForKf = UINT64_MAX;

private:
    uint64_t id_;
    uint64_t firstKfId_;
    Eigen::Vector3d position_;
    Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
    // In the object: a 1x32 cv::Mat took two heap blocks and a header, about
    // 300 bytes a point (a flight's map holds hundreds of thousands).
    std::array<uint8_t, 32> descriptor_{};
    Observations observations_;
    KeyFramePtr reference_;
    MapPointPtr replacedBy_;
    double minDistance_ = 0, maxDistance_ = 0;
    int visible_ = 1, found_ = 1;
    BadIds* badIds_ = nullptr;
    bool bad_ = false;

    void markBad();
    // First view of a keyframe id not below `keyFrameId`; find(): of exactly it, or end().
    Observations::const_iterator lowerBound(uint64_t keyFrameId) const;
    Observations::const_iterator find(uint64_t keyFrameId) const;
};

}  // namespace slam
