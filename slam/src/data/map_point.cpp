#include "slam/data/map_point.h"

#include <algorithm>
#include <limits>

#include "slam/data/keyframe.h"
#include "slam/match/descriptor.h"

namespace slam {

MapPoint::MapPoint(uint64_t id, const Eigen::Vector3d& position, const KeyFramePtr& reference)
    : id_(id), firstKfId_(reference ? reference->id() : 0), position_(position), reference_(reference) {}

MapPoint::Observations::const_iterator MapPoint::lowerBound(uint64_t keyFrameId) const {
    return std::lower_bound(observations_.begin(), observations_.end(), keyFrameId,
                            [](const auto& o, uint64_t id) { return o.first < id; });
}

MapPoint::Observations::const_iterator MapPoint::find(uint64_t keyFrameId) const {
    const auto it = lowerBound(keyFrameId);
    return it != observations_.end() && it->first == keyFrameId ? it : observations_.end();
}

void MapPoint::addObservation(const KeyFramePtr& kf, int index) {
    const auto at = lowerBound(kf->id());
    if (at != observations_.end() && at->first == kf->id())
        observations_[static_cast<size_t>(at - observations_.begin())].second = Observation{kf, index};
    else
        observations_.insert(at, {kf->id(), Observation{kf, index}});
}

bool MapPoint::eraseObservation(const KeyFrame& kf) {
    auto it = find(kf.id());
    if (it == observations_.end()) return false;
    const Observation o = it->second;
    if (o.keyframe->mapPoint(o.index).get() == this) o.keyframe->eraseMapPoint(o.index);
    observations_.erase(it);
    if (reference_.get() == &kf) reference_ = observations_.empty() ? nullptr : observations_.begin()->second.keyframe;
    if (observations_.size() <= 2) {
        setBad();
        return true;
    }
    return false;
}

int MapPoint::indexIn(const KeyFrame& kf) const {
    auto it = find(kf.id());
    return it == observations_.end() ? -1 : it->second.index;
}

bool MapPoint::isObservedBy(const KeyFrame& kf) const { return find(kf.id()) != observations_.end(); }

void MapPoint::markBad() {
    bad_ = true;
    if (badIds_) badIds_->push_back(id_);
}

void MapPoint::setBad() {
    if (bad_) return;
    markBad();
    auto obs = std::move(observations_);
    observations_.clear();
    for (auto& [id, o] : obs)
        if (o.keyframe->mapPoint(o.index).get() == this) o.keyframe->eraseMapPoint(o.index);
    reference_.reset();
}

void MapPoint::replaceWith(const MapPointPtr& other) {
    if (other.get() == this || bad_) return;
    auto obs = std::move(observations_);
    observations_.clear();
    for (auto& [id, o] : obs) {
        if (!other->isObservedBy(*o.keyframe)) {
            o.keyframe->setMapPoint(o.index, other);
            other->addObservation(o.keyframe, o.index);
        } else {
            o.keyframe->eraseMapPoint(o.index);
        }
    }
    other->increaseFound(found_);
    other->increaseVisible(visible_);
    other->computeDistinctiveDescriptor();
    markBad();
    replacedBy_ = other;
    reference_.reset();
}

void MapPoint::computeDistinctiveDescriptor() {
    std::vector<const uint8_t*> descs;
    descs.reserve(observations_.size());
    for (auto& [id, o] : observations_)
        if (!o.keyframe->isBad()) descs.push_back(o.keyframe->descriptor(o.index));
    if (descs.empty()) return;
    const size_t n = descs.size();
    std::vector<int> dist(n * n, 0);
    for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) dist[i * n + j] = dist[j * n + i] = descriptorDistance(descs[i], descs[j]);
    int best = std::numeric_limits<int>::max();
    size_t bestIdx = 0;
    std::vector<int> row(n);
    for (size_t i = 0; i < n; ++i) {
        std::copy(dist.begin() + static_cast<long>(i * n), dist.begin() + static_cast<long>((i + 1) * n), row.begin());
        std::nth_element(row.begin(), row.begin() + static_cast<long>((n - 1) / 2), row.end());
        const int median = row[(n - 1) / 2];
        if (median < best) {
            best = median;
            bestIdx = i;
        }
    }
    std::copy(descs[bestIdx], descs[bestIdx] + 32, descriptor_.begin());
}

void MapPoint::updateNormalAndDepth(const ScaleLevels& levels) {
    if (bad_ || observations_.empty() || !reference_) return;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (auto& [id, o] : observations_) {
        Eigen::Vector3d d = position_ - o.keyframe->centre();
        n += d.normalized();
    }
    const int refIdx = indexIn(*reference_);
    if (refIdx < 0) return;
    const double dist = (position_ - reference_->centre()).norm();
    const int level = reference_->keysUn()[static_cast<size_t>(refIdx)].octave;
    const double levelScale = static_cast<double>(levels.scale[static_cast<size_t>(level)]);
    maxDistance_ = dist * levelScale;
    minDistance_ = maxDistance_ / static_cast<double>(levels.scale.back());
    normal_ = n / static_cast<double>(observations_.size());
}

int MapPoint::predictLevel(double dist, const ScaleLevels& levels) const {
    return levels.predictLevel(dist, maxDistance_);
}

}  // namespace slam
