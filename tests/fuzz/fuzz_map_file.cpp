// Fuzz target: slam::parseMap(), the loader of saved maps (SlamSystem::loadMap;
// slamd writes them as map_file). The input's last 8 bytes are replaced by its
// checksum, so that mutations reach the content checks instead of stopping at
// the checksum. Oracle: the loader either refuses with an error or yields a map
// whose links are consistent and whose numbers finite (what tracking and
// mapping assume of a map). The seeds are version 1 files, so their features
// are moved to where their level pixels lie on the way in; a mutated version
// field reaches version 3, which keeps them.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "map_fixture.h"
#include "slam/data/map.h"
#include "slam/data/map_file.h"

namespace {

// The camera and pyramid of the seed maps (tests/fuzz/corpus/map_file/ was
// written from MapFixture maps): one fixture, made once.
const slam::test::MapFixture& fixture() {
    static const slam::test::MapFixture f(1, 1);
    return f;
}

void checkConsistent(const slam::Map& map) {
    for (const auto& [id, mp] : map.mapPoints()) {
        FUZZ_CHECK(id < map.peekNextMapPointId(), "point id at or above the id counter");
        FUZZ_CHECK(!mp->isBad() && mp->numObservations() > 0, "a loaded point without observations");
        FUZZ_CHECK(mp->position().allFinite(), "a loaded point off the finite numbers");
        FUZZ_CHECK(mp->referenceKeyFrame() && mp->isObservedBy(*mp->referenceKeyFrame()),
                   "a point whose reference keyframe does not observe it");
        for (const auto& [kid, o] : mp->observations()) {
            FUZZ_CHECK(map.keyframes().count(kid) && map.keyframes().at(kid) == o.keyframe,
                       "an observation by a keyframe outside the map");
            FUZZ_CHECK(o.keyframe->mapPoint(o.index) == mp, "an observation the keyframe does not hold");
        }
    }
    for (const auto& [id, kf] : map.keyframes()) {
        FUZZ_CHECK(id < map.peekNextKeyFrameId(), "keyframe id at or above the id counter");
        FUZZ_CHECK(kf->pose().translation().allFinite() && kf->pose().rotation().coeffs().allFinite(),
                   "a keyframe pose off the finite numbers");
        for (int i = 0; i < kf->numFeatures(); ++i) {
            const auto& kp = kf->keysUn()[static_cast<size_t>(i)];
            FUZZ_CHECK(std::isfinite(kp.pt.x) && std::isfinite(kp.pt.y), "a feature position off the finite numbers");
            const auto& mp = kf->mapPoint(i);
            if (!mp) continue;
            FUZZ_CHECK(map.mapPoints().count(mp->id()) && map.mapPoints().at(mp->id()) == mp,
                       "a keyframe holding a point outside the map");
            FUZZ_CHECK(mp->indexIn(*kf) == i, "a keyframe holding a point that does not see it there");
        }
        size_t steps = 0;
        for (const slam::KeyFrame* k = kf.get(); k->parent(); k = k->parent().get())
            FUZZ_CHECK(++steps <= map.numKeyFrames(), "a loop in the spanning tree");
    }
}

void check(const std::string& bytes, const slam::PinholeCamera& camera) {
    slam::Map map;
    auto info = slam::parseMap(bytes, "fuzz.map", map, camera, fixture().levels, 0);
    if (!info) {
        FUZZ_CHECK(map.numKeyFrames() == 0 && map.numMapPoints() == 0, "a refused file left a partial map");
        FUZZ_CHECK(info.error().message.rfind("fuzz.map: ", 0) == 0, "an error that does not name the file");
        return;
    }
    FUZZ_CHECK(info->keyframes == map.numKeyFrames() && info->points == map.numMapPoints(),
               "counts that disagree with the map");
    checkConsistent(map);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    if (bytes.size() >= 16) {
        // As the loader sums it: by the version after the 8-byte magic.
        std::uint32_t version = 0;
        std::memcpy(&version, bytes.data() + 8, sizeof(version));
        const std::uint64_t h = slam::mapFileChecksum(std::string_view(bytes).substr(0, bytes.size() - 8), version);
        std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
    }
    // The fixture's camera, and the fixture's with the file's distortion
    // coefficients (at offset 60, after the magic, version, vocabulary id,
    // fx fy cx cy, width and height), so that the features of old files
    // also move through a lens model (seed
    // fixture_2kf_6pt_euroc_distortion.map).
    check(bytes, fixture().camera);
    if (bytes.size() >= 100) {
        slam::CameraIntrinsics in = fixture().camera.intrinsics();
        std::memcpy(in.distortion.data(), bytes.data() + 60, sizeof(double) * in.distortion.size());
        auto lens = slam::PinholeCamera::create(in);
        if (lens && lens->distorted()) check(bytes, *lens);
    }
    return 0;
}
