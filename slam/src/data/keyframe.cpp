#include "slam/data/keyframe.h"

#include <algorithm>

#include "slam/camera/pinhole_camera.h"
#include "slam/data/frame.h"

namespace slam {

namespace {
// What a culled keyframe holds instead of its features.
const std::shared_ptr<const std::vector<cv::KeyPoint>>& noFeatures() {
    static const auto none = std::make_shared<const std::vector<cv::KeyPoint>>();
    return none;
}
}  // namespace

KeyFrame::KeyFrame(uint64_t id, const Frame& frame)
    : id_(id),
      frameId_(frame.id()),
      timestamp_(frame.timestamp()),
      Tcw_(frame.pose()),
      camera_(&frame.camera()),
      levels_(&frame.levels()),
      keysUn_(std::make_shared<const std::vector<cv::KeyPoint>>(frame.keysUn())),
      descriptors_(frame.descriptors()),
      grid_(frame.grid()),
      mapPoints_(frame.mapPoints) {}

KeyFrame::KeyFrame(const KeyFrameData& d, const PinholeCamera& camera, const ScaleLevels& levels)
    : id_(d.id),
      frameId_(d.frameId),
      timestamp_(d.timestamp),
      Tcw_(d.Tcw),
      camera_(&camera),
      levels_(&levels),
      keysUn_(std::make_shared<const std::vector<cv::KeyPoint>>(d.keysUn)),
      descriptors_(d.descriptors),
      grid_(d.keysUn, camera.undistortedBounds()),
      mapPoints_(d.keysUn.size()) {}

int KeyFrame::trackedMapPoints(int minObs) const {
    int n = 0;
    for (const auto& mp : mapPoints_)
        if (mp && !mp->isBad() && mp->numObservations() >= minObs) ++n;
    return n;
}

std::vector<MapPointPtr> KeyFrame::goodMapPoints() const {
    std::vector<MapPointPtr> out;
    for (const auto& mp : mapPoints_)
        if (mp && !mp->isBad()) out.push_back(mp);
    return out;
}

void KeyFrame::addConnection(const KeyFramePtr& kf, int w) {
    auto it = connections_.find(kf->id());
    if (it != connections_.end() && it->second.second == w) return;
    connections_[kf->id()] = {kf, w};
    updateOrder();
}

void KeyFrame::eraseConnection(const KeyFrame& kf) {
    if (connections_.erase(kf.id())) updateOrder();
}

void KeyFrame::updateOrder() {
    std::vector<std::pair<int, KeyFramePtr>> v;
    v.reserve(connections_.size());
    for (auto& [id, c] : connections_) v.emplace_back(c.second, c.first);
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
        if (a.first != b.first) return a.first > b.first;
        return a.second->id() < b.second->id();
    });
    ordered_.clear();
    orderedWeights_.clear();
    for (auto& [w, kf] : v) {
        ordered_.push_back(kf);
        orderedWeights_.push_back(w);
    }
}

void KeyFrame::updateConnections() {
    std::map<uint64_t, std::pair<KeyFramePtr, int>> counter;
    for (const auto& mp : mapPoints_) {
        if (!mp || mp->isBad()) continue;
        for (const auto& [kid, o] : mp->observations()) {
            if (kid == id_ || o.keyframe->isBad()) continue;
            auto& c = counter[kid];
            c.first = o.keyframe;
            ++c.second;
        }
    }
    if (counter.empty()) return;
    constexpr int kThreshold = 15;
    int maxW = 0;
    KeyFramePtr maxKf;
    connections_.clear();
    for (auto& [kid, c] : counter) {
        if (c.second > maxW) {
            maxW = c.second;
            maxKf = c.first;
        }
        if (c.second >= kThreshold) {
            connections_[kid] = c;
            c.first->addConnection(shared_from_this(), c.second);
        }
    }
    if (connections_.empty()) {
        connections_[maxKf->id()] = {maxKf, maxW};
        maxKf->addConnection(shared_from_this(), maxW);
    }
    updateOrder();
    if (firstConnection_ && !origin_ && !ordered_.empty()) {
        changeParent(ordered_.front());
        firstConnection_ = false;
    }
}

std::vector<KeyFramePtr> KeyFrame::bestCovisibles(size_t n) const {
    if (ordered_.size() <= n) return ordered_;
    return {ordered_.begin(), ordered_.begin() + static_cast<long>(n)};
}

int KeyFrame::weight(const KeyFrame& kf) const {
    auto it = connections_.find(kf.id());
    return it == connections_.end() ? 0 : it->second.second;
}

void KeyFrame::changeParent(const KeyFramePtr& p) {
    if (parent_) parent_->children_.erase(id_);
    parent_ = p;
    if (p) p->children_[id_] = this;
}

void KeyFrame::setBad() {
    if (bad_ || origin_) return;
    for (auto& [kid, c] : connections_) c.first->eraseConnection(*this);
    for (size_t i = 0; i < mapPoints_.size(); ++i)
        if (mapPoints_[i]) {
            auto mp = mapPoints_[i];
            mapPoints_[i].reset();
            mp->eraseObservation(*this);
        }
    connections_.clear();
    ordered_.clear();
    orderedWeights_.clear();

    // Re-parent the children: repeatedly attach the child with the strongest
    // covisibility to a keyframe already in the tree (the parent candidates).
    std::map<uint64_t, KeyFrame*> parentCandidates;
    if (parent_) parentCandidates[parent_->id()] = parent_.get();
    auto children = children_;
    while (!children.empty()) {
        int bestW = -1;
        KeyFrame* bestChild = nullptr;
        KeyFramePtr bestParent;
        for (auto& [cid, child] : children) {
            if (child->isBad()) continue;
            for (const auto& cov : child->covisibles()) {
                if (!parentCandidates.count(cov->id())) continue;
                const int w = child->weight(*cov);
                if (w > bestW) {
                    bestW = w;
                    bestChild = child;
                    bestParent = cov;
                }
            }
        }
        if (!bestChild) break;
        bestChild->changeParent(bestParent);
        parentCandidates[bestChild->id()] = bestChild;
        children.erase(bestChild->id());
    }
    for (auto& [cid, child] : children) child->changeParent(parent_);
    if (parent_) {
        parent_->children_.erase(id_);
        Tcp_ = Tcw_ * parent_->pose().inverse();
    }
    children_.clear();
    bad_ = true;
    if (badIds_) badIds_->push_back(id_);
    // What stays is what a culled keyframe is still asked for: its id,
    // times and pose through the spanning tree (frames referenced to it).
    // Its features would otherwise stay alive with every frame record.
    keysUn_ = noFeatures();
    descriptors_ = cv::Mat();
    grid_ = FeatureGrid();
    mapPoints_ = {};
}

void KeyFrame::clearLinks() {
    for (auto& mp : mapPoints_) mp.reset();
    connections_.clear();
    ordered_.clear();
    orderedWeights_.clear();
    children_.clear();
    loopEdges_.clear();
    parent_.reset();
}

double KeyFrame::sceneMedianDepth() const {
    std::vector<double> depths;
    depths.reserve(mapPoints_.size());
    for (const auto& mp : mapPoints_)
        if (mp && !mp->isBad()) depths.push_back((Tcw_ * mp->position()).z());
    if (depths.empty()) return -1.0;
    auto mid = depths.begin() + static_cast<long>((depths.size() - 1) / 2);
    std::nth_element(depths.begin(), mid, depths.end());
    return *mid;
}

bool KeyFrame::inImage(double u, double v) const {
    const auto& b = camera_->undistortedBounds();
    return u >= b[0] && u < b[1] && v >= b[2] && v < b[3];
}

SE3 keyFramePose(const KeyFrame& kf) {
    // A culled keyframe keeps its pose relative to its parent at culling time.
    SE3 Tcw_rel;  // accumulated T_c_parentchain
    const KeyFrame* k = &kf;
    while (k->isBad() && k->parent()) {
        Tcw_rel = Tcw_rel * k->poseToParent();
        k = k->parent().get();
    }
    return Tcw_rel * k->pose();
}

}  // namespace slam
