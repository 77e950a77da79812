#pragma once
// A keyframe: a frame kept in the map, with its features, its map-point
// associations, its covisibility links and its place in the spanning tree.
// Thread-compatibility: as MapPoint (accesses serialised by the pipeline).

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/data/map_point.h"
#include "slam/data/scale_levels.h"
#include "slam/feature/feature_grid.h"
#include "slam/geometry/se3.h"

namespace slam {

class Frame;
class PinholeCamera;

// What a keyframe is made of, apart from its links (map files).
struct KeyFrameData {
    uint64_t id = 0, frameId = 0;
    double timestamp = 0;
    SE3 Tcw;
    std::vector<cv::KeyPoint> keysUn;
    cv::Mat descriptors;
};

class KeyFrame : public std::enable_shared_from_this<KeyFrame> {
public:
    KeyFrame(uint64_t id, const Frame& frame);
    KeyFrame(const KeyFrameData& data, const PinholeCamera& camera, const ScaleLevels& levels);

    uint64_t id() const { return id_; }
    uint64_t frameId() const { return frameId_; }
    double timestamp() const { return timestamp_; }

    const SE3& pose() const { return Tcw_; }
    void setPose(const SE3& Tcw) { Tcw_ = Tcw; }
    Eigen::Vector3d centre() const { return Tcw_.centre(); }

    const PinholeCamera& camera() const { return *camera_; }
    const ScaleLevels& levels() const { return *levels_; }
    int numFeatures() const { return static_cast<int>(keysUn_->size()); }
    const std::vector<cv::KeyPoint>& keysUn() const { return *keysUn_; }
    const cv::Mat& descriptors() const { return descriptors_; }
    // The features never change while the keyframe holds them (setBad()
    // lets go of them, never edits them): a holder of these buffers may read
    // them on any thread without the map's lock (a map save does).
    const std::shared_ptr<const std::vector<cv::KeyPoint>>& sharedKeysUn() const { return keysUn_; }
    const uint8_t* descriptor(int i) const { return descriptors_.ptr<uint8_t>(i); }
    const FeatureGrid& grid() const { return grid_; }

    // Map-point associations, one slot per feature.
    const std::vector<MapPointPtr>& mapPoints() const { return mapPoints_; }
    const MapPointPtr& mapPoint(int i) const { return mapPoints_[static_cast<size_t>(i)]; }
    void setMapPoint(int i, const MapPointPtr& mp) { mapPoints_[static_cast<size_t>(i)] = mp; }
    void eraseMapPoint(int i) { mapPoints_[static_cast<size_t>(i)].reset(); }
    // Good points observed by at least minObs keyframes.
    int trackedMapPoints(int minObs) const;
    std::vector<MapPointPtr> goodMapPoints() const;

    // Covisibility graph: weight = number of shared map points (>= 15, or the
    // best one when none reaches it). Ordered by weight, then id.
    void updateConnections();
    void addConnection(const KeyFramePtr& kf, int weight);
    void eraseConnection(const KeyFrame& kf);
    std::vector<KeyFramePtr> bestCovisibles(size_t n) const;
    const std::vector<KeyFramePtr>& covisibles() const { return ordered_; }
    int weight(const KeyFrame& kf) const;

    // Spanning tree.
    // The child holds its parent (a bad keyframe keeps its parent alive so
    // frames referenced to it still resolve); parents point to children weakly.
    const KeyFramePtr& parent() const { return parent_; }
    const std::map<uint64_t, KeyFrame*>& children() const { return children_; }
    void changeParent(const KeyFramePtr& p);
    // Pose relative to the parent, frozen when the keyframe is set bad.
    const SE3& poseToParent() const { return Tcp_; }
    void addLoopEdge(const KeyFramePtr& kf) { loopEdges_[kf->id()] = kf; }
    const std::map<uint64_t, KeyFramePtr>& loopEdges() const { return loopEdges_; }

    // The map's first keyframe (Map::setFirstKeyFrame): the root of the
    // spanning tree, fixed in local adjustments, never culled. Its id is 0
    // only in a map that was never reset: after a rejected initial map the
    // next initialisation's keyframes continue the ids.
    bool isOrigin() const { return origin_; }
    void markOrigin() { origin_ = true; }

    bool isBad() const { return bad_; }
    // Removes the keyframe from the graph: detaches its points, erases its
    // covisibility links and re-parents its children (ORB-SLAM's rule).
    void setBad();
    // Breaks every owning link (map teardown).
    void clearLinks();
    // The map's business (Map::addKeyFrame): null, when in no map, records nothing.
    void setBadIds(BadIds* ids) { badIds_ = ids; }

    // Median depth of the keyframe's map points (scale normalisation, baselines).
    double sceneMedianDepth() const;
    bool inImage(double u, double v) const;

    uint64_t localBaForKf = UINT64_MAX;
    uint64_t fixedBaForKf = UINT64_MAX;
    uint64_t localForFrame = UINT64_MAX;
    uint64_t fuseTargetForKf = UINT64_MAX;

private:
    void updateOrder();

    uint64_t id_, frameId_;
    double timestamp_;
    SE3 Tcw_;
    const PinholeCamera* camera_;
    const ScaleLevels* levels_;
    std::shared_ptr<const std::vector<cv::KeyPoint>> keysUn_;  // never null
    cv::Mat descriptors_;
    FeatureGrid grid_;
    std::vector<MapPointPtr> mapPoints_;

    std::map<uint64_t, std::pair<KeyFramePtr, int>> connections_;
    std::vector<KeyFramePtr> ordered_;
    std::vector<int> orderedWeights_;
    KeyFramePtr parent_;
    SE3 Tcp_;
    std::map<uint64_t, KeyFrame*> children_;
    std::map<uint64_t, KeyFramePtr> loopEdges_;
    bool firstConnection_ = true;
    bool origin_ = false;
    bool bad_ = false;
    BadIds* badIds_ = nullptr;
};

// The pose of a keyframe, following the spanning tree for culled ones (each
// keeps its pose relative to its parent from the moment it was culled).
SE3 keyFramePose(const KeyFrame& kf);

}  // namespace slam
