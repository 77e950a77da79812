// Micro benchmark of the map's bookkeeping that a long flight makes large
// (not a test), each against the way it was done before, in this process:
//   bench_map [--benchmark_filter=Purge]
// * BM_Purge/<points>/<way>: dropping the 50 points a keyframe's culling
//   set bad. Way 0 (now) is Map::purgeBad(), which visits only the points
//   set bad; way 1 (before) walks every point for them first, as
//   purgeBad() did.
// * BM_SaveLocked/<keyframes>/<features>/<way>: what a map save holds the
//   SLAM lock for, on maps of keyframes with that many features each, every
//   one a map point seen by most keyframes; BM_SaveLockedFlight/<keyframes>/
//   <way> on a map shaped like a flight's (1000 features per keyframe, 110
//   new points each, seen by 4 keyframes). Both ways measure the size and
//   encode into a buffer allocated and faulted in beforehand (untimed), the
//   checksum left to after the lock. Way 0 (now) leaves the keyframes'
//   features out, to be written after the lock (encodeMapPayloadDeferred,
//   SlamSystem::saveMap; the filling is untimed); way 1 (before) encodes
//   them under the lock too (encodeMapPayload). Both walk the map once, and
//   the size skips features and observations instead of counting each: the
//   build before these ways walked it twice more, so way 1 understates what
//   it held the lock for (a 400- and a 2000-keyframe flight: 15-17 and
//   76-80 ms there, measured in a process of its own run by turns with this
//   one, against 6-7 and 44-51 ms for way 1 and 2.8-3.3 and 25-31 ms for
//   way 0, with the points' views in a sorted vector).
// After the table: before / now per benchmark and size.
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_main.h"
#include "map_fixture.h"
#include "slam/data/map_file.h"

namespace {

using slam::test::MapFixture;

// Points seen by most of the keyframes, each of which has one feature per point.
MapFixture& fixture(int keyframes, int points) {
    static std::map<std::pair<int, int>, std::unique_ptr<MapFixture>> made;
    auto& f = made[{keyframes, points}];
    if (!f) f = std::make_unique<MapFixture>(keyframes, points);
    return *f;
}

void BM_Purge(benchmark::State& state) {
    MapFixture& f = fixture(3, static_cast<int>(state.range(0)));
    const bool walk = state.range(1) == 1;
    auto next = f.map.mapPoints().begin();
    for (auto _ : state) {
        state.PauseTiming();
        for (int i = 0; i < 50 && next != f.map.mapPoints().end(); ++i, ++next) next->second->setBad();
        state.ResumeTiming();
        if (walk) {
            size_t bad = 0;
            for (const auto& [id, mp] : f.map.mapPoints()) bad += mp->isBad() ? 1 : 0;
            benchmark::DoNotOptimize(bad);
        }
        f.map.purgeBad();
    }
    state.SetLabel(walk ? "walk every point" : "visit the bad ones");
}
// 100 iterations of 50 points each leave every size with points to set bad.
BENCHMARK(BM_Purge)->ArgsProduct({{20000, 200000}, {0, 1}})->Iterations(100)->Unit(benchmark::kMicrosecond);

// The shape of a flight's map: keyframes of 1000 features, each adding 110
// points that it and the next three keyframes see (MH05's segment: 110
// keyframes, 11 900 points, about 4 observations each).
struct FlightMap {
    MapFixture base{1, 1};  // the camera and levels; its map is not used
    slam::Map map;
    explicit FlightMap(int keyframes) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> ux(0, 640), uy(0, 480);
        std::vector<slam::KeyFramePtr> kfs;
        for (int k = 0; k < keyframes; ++k) {
            slam::KeyFrameData d;
            d.id = map.nextKeyFrameId();
            d.frameId = static_cast<uint64_t>(k) * 5;
            d.timestamp = 0.25 * k;
            d.Tcw = slam::SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.05 * k, 0, 0));
            d.descriptors = cv::Mat(1000, 32, CV_8U);
            cv::randu(d.descriptors, 0, 256);
            for (int i = 0; i < 1000; ++i) d.keysUn.emplace_back(ux(rng), uy(rng), 31.f, 0.f, 1.f, i % 8);
            kfs.push_back(std::make_shared<slam::KeyFrame>(d, base.camera, base.levels));
            map.addKeyFrame(kfs.back());
        }
        map.setFirstKeyFrame(kfs.front());
        for (int k = 0; k + 3 < keyframes; ++k)
            for (int i = 0; i < 110; ++i) {
                auto mp = std::make_shared<slam::MapPoint>(map.nextMapPointId(),
                                                           Eigen::Vector3d(0.05 * k + 0.01 * i, 0.1, 5.0), kfs[k]);
                for (int j = 0; j < 4; ++j) {
                    const int idx = 110 * j + i;  // a slot of its own in every keyframe that sees it
                    mp->addObservation(kfs[k + j], idx);
                    kfs[k + j]->setMapPoint(idx, mp);
                }
                map.addMapPoint(mp);
            }
    }
};

FlightMap& flight(int keyframes) {
    static std::map<int, std::unique_ptr<FlightMap>> made;
    auto& f = made[keyframes];
    if (!f) f = std::make_unique<FlightMap>(keyframes);
    return *f;
}

// What the lock is held for: the size, then the payload into a buffer
// faulted in beforehand, without the features (way 0, now; they are written
// after, untimed) or with them (way 1, before).
void saveLocked(benchmark::State& state, const slam::Map& map, const slam::PinholeCamera& camera,
                const slam::ScaleLevels& levels, bool before) {
    for (auto _ : state) {
        state.PauseTiming();
        const size_t guess = slam::encodedMapSize(map, camera);
        std::string bytes(guess + guess / 8 + 4096, '\0');
        state.ResumeTiming();
        benchmark::DoNotOptimize(slam::encodedMapSize(map, camera));
        if (before) {
            slam::encodeMapPayload(map, camera, levels, 0, bytes);
        } else {
            const slam::DeferredFeatures later = slam::encodeMapPayloadDeferred(map, camera, levels, 0, bytes);
            state.PauseTiming();
            slam::fillMapFeatures(later, bytes);
            state.ResumeTiming();
        }
        benchmark::DoNotOptimize(bytes.data());
        state.PauseTiming();
        state.counters["MB"] = static_cast<double>(bytes.size()) / 1e6;
        bytes = {};
        state.ResumeTiming();
    }
    state.SetLabel(before ? "features under the lock" : "features after it");
}

void BM_SaveLockedFlight(benchmark::State& state) {
    FlightMap& m = flight(static_cast<int>(state.range(0)));
    saveLocked(state, m.map, m.base.camera, m.base.levels, state.range(1) == 1);
}
BENCHMARK(BM_SaveLockedFlight)->ArgsProduct({{400, 2000}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_SaveLocked(benchmark::State& state) {
    MapFixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    saveLocked(state, f.map, f.camera, f.levels, state.range(2) == 1);
}
// 3 keyframes of many features; 40 and 400 keyframes of ORB-SLAM2's 1000.
BENCHMARK(BM_SaveLocked)
    ->ArgsProduct({{3}, {20000, 200000}, {0, 1}})
    ->ArgsProduct({{40, 400}, {1000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    kpnslam::test::TwoWayRatioReporter reporter("now", "before");
    return kpnslam::test::runBenchmarks(argc, argv, &reporter);
}
