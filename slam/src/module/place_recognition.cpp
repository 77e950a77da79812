#include "slam/module/place_recognition.h"

#include <algorithm>

#include "slam/data/map_point.h"

namespace slam {

namespace {
constexpr size_t kGroupSize = 10;  // covisible keyframes a candidate groups with
}

PlaceRecognition::PlaceRecognition(const Map& map, const Vocabulary& vocabulary)
    : map_(map), vocabulary_(vocabulary), database_(vocabulary) {}

BowDescription PlaceRecognition::describe(const cv::Mat& descriptors) const {
    BowDescription d;
    vocabulary_.transform(descriptors, std::max(0, vocabulary_.depth() - 2), d.bow, d.features);
    return d;
}

void PlaceRecognition::add(const KeyFrame& kf) {
    if (described_.count(kf.id())) return;
    BowDescription d = describe(kf.descriptors());
    // The only error is a word outside the vocabulary, impossible for a
    // vector this vocabulary made.
    (void)database_.add(static_cast<int>(kf.id()), d.bow);
    described_.emplace(kf.id(), std::move(d));
}

void PlaceRecognition::addAll() {
    for (const auto& [id, kf] : map_.keyframes())
        if (!kf->isBad()) add(*kf);
}

void PlaceRecognition::clear() {
    database_.clear();
    described_.clear();
}

const BowDescription* PlaceRecognition::find(uint64_t keyFrameId) const {
    auto it = described_.find(keyFrameId);
    return it == described_.end() ? nullptr : &it->second;
}

void PlaceRecognition::dropCulled() {
    std::vector<uint64_t> gone;
    for (const auto& [id, d] : described_) {
        auto it = map_.keyframes().find(id);
        if (it == map_.keyframes().end() || it->second->isBad()) gone.push_back(id);
    }
    for (uint64_t id : gone) {
        database_.erase(static_cast<int>(id));
        described_.erase(id);
    }
}

KeyFramePtr PlaceRecognition::lookup(int id) const {
    auto it = map_.keyframes().find(static_cast<uint64_t>(id));
    if (it == map_.keyframes().end() || it->second->isBad()) return nullptr;
    return it->second;
}

CovisiblesFn PlaceRecognition::covisibles() const {
    return [this](int id) {
        std::vector<int> out;
        if (auto kf = lookup(id))
            for (const auto& c : kf->bestCovisibles(kGroupSize))
                if (!c->isBad()) out.push_back(static_cast<int>(c->id()));
        return out;
    };
}

std::vector<KeyFramePtr> PlaceRecognition::relocalisationCandidates(const BowVector& query) {
    dropCulled();
    std::vector<KeyFramePtr> out;
    for (const auto& c : database_.relocalisationCandidates(query, covisibles(), {}))
        if (auto kf = lookup(c.id)) out.push_back(kf);
    return out;
}

std::vector<KeyFramePtr> PlaceRecognition::loopCandidates(const KeyFrame& kf, double minScore) {
    dropCulled();
    const BowDescription* d = find(kf.id());
    if (!d) return {};
    std::vector<int> excluded{static_cast<int>(kf.id())};
    for (const auto& c : kf.covisibles()) excluded.push_back(static_cast<int>(c->id()));
    PlaceQueryParams params;
    params.minScore = minScore;
    std::vector<KeyFramePtr> out;
    for (const auto& c : database_.loopCandidates(d->bow, excluded, covisibles(), params))
        if (auto cand = lookup(c.id)) out.push_back(cand);
    return out;
}

double PlaceRecognition::score(const KeyFrame& a, const KeyFrame& b) const {
    const BowDescription* da = find(a.id());
    const BowDescription* db = find(b.id());
    return da && db ? vocabulary_.score(da->bow, db->bow) : 0.0;
}

namespace {
std::vector<uint8_t> goodPointMask(const KeyFrame& kf) {
    std::vector<uint8_t> mask(static_cast<size_t>(kf.numFeatures()), 0);
    for (int i = 0; i < kf.numFeatures(); ++i) {
        const auto& mp = kf.mapPoint(i);
        mask[static_cast<size_t>(i)] = mp && !mp->isBad();
    }
    return mask;
}
std::vector<float> anglesOf(const std::vector<cv::KeyPoint>& keys) {
    std::vector<float> a;
    a.reserve(keys.size());
    for (const auto& k : keys) a.push_back(k.angle);
    return a;
}
}  // namespace

int PlaceRecognition::matchToKeyFrame(const BowDescription& image, const cv::Mat& descriptors,
                                      const std::vector<cv::KeyPoint>& keys, const KeyFrame& kf,
                                      std::vector<MapPointPtr>& out, double ratio) const {
    out.assign(keys.size(), nullptr);
    const BowDescription* dk = find(kf.id());
    if (!dk) return 0;
    BowMatchParams params;
    params.ratio = ratio;
    const auto matches = BowMatcher(params).match(dk->features, kf.descriptors(), image.features, descriptors,
                                                  goodPointMask(kf), {}, anglesOf(kf.keysUn()), anglesOf(keys));
    int n = 0;
    for (const auto& m : matches) {
        out[static_cast<size_t>(m.index2)] = kf.mapPoint(m.index1);
        ++n;
    }
    return n;
}

int PlaceRecognition::matchKeyFrames(const KeyFrame& a, const KeyFrame& b, std::vector<MapPointPtr>& out,
                                     double ratio) const {
    out.assign(static_cast<size_t>(a.numFeatures()), nullptr);
    const BowDescription* da = find(a.id());
    const BowDescription* db = find(b.id());
    if (!da || !db) return 0;
    BowMatchParams params;
    params.ratio = ratio;
    const auto matches = BowMatcher(params).match(da->features, a.descriptors(), db->features, b.descriptors(),
                                                  goodPointMask(a), goodPointMask(b), anglesOf(a.keysUn()),
                                                  anglesOf(b.keysUn()));
    int n = 0;
    for (const auto& m : matches) {
        out[static_cast<size_t>(m.index1)] = b.mapPoint(m.index2);
        ++n;
    }
    return n;
}

}  // namespace slam
