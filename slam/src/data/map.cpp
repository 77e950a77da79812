#include "slam/data/map.h"

namespace slam {

void Map::addKeyFrame(const KeyFramePtr& kf) {
    keyframes_[kf->id()] = kf;
    kf->setBadIds(badKeyFrames_.get());
    if (kf->isBad()) badKeyFrames_->push_back(kf->id());
}

void Map::addMapPoint(const MapPointPtr& mp) {
    points_[mp->id()] = mp;
    mp->setBadIds(badPoints_.get());
    if (mp->isBad()) badPoints_->push_back(mp->id());
}

namespace {

// Erases the objects of `ids` that are still in `objects` and bad (an id
// may have come back with a new object, or been purged already).
template <typename Ptr>
void purge(std::map<uint64_t, Ptr>& objects, BadIds& ids) {
    for (uint64_t id : ids) {
        auto it = objects.find(id);
        if (it == objects.end() || !it->second->isBad()) continue;
        it->second->setBadIds(nullptr);
        objects.erase(it);
    }
    ids.clear();
}

}  // namespace

void Map::purgeBad() {
    purge(points_, *badPoints_);
    purge(keyframes_, *badKeyFrames_);
}

void Map::clear() {
    for (auto& [id, kf] : keyframes_) {
        kf->clearLinks();
        kf->setBadIds(nullptr);
    }
    for (auto& [id, mp] : points_) {
        mp->setBadIds(nullptr);
        mp->setBad();
    }
    keyframes_.clear();
    points_.clear();
    badKeyFrames_->clear();
    badPoints_->clear();
    first_.reset();
}

}  // namespace slam
