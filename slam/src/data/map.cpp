#include "slam/data/map.h"

namespace slam {

void Map::purgeBad() {
    for (auto it = points_.begin(); it != points_.end();)
        it = it->second->isBad() ? points_.erase(it) : std::next(it);
    for (auto it = keyframes_.begin(); it != keyframes_.end();)
        it = it->second->isBad() ? keyframes_.erase(it) : std::next(it);
}

void Map::clear() {
    for (auto& [id, kf] : keyframes_) kf->clearLinks();
    for (auto& [id, mp] : points_) mp->setBad();
    keyframes_.clear();
    points_.clear();
    first_.reset();
}

}  // namespace slam
