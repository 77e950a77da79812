// Micro benchmark of the map's bookkeeping that a long flight makes large
// (not a test), each against the way it was done before, in this process:
//   bench_map [--benchmark_filter=Purge]
// * BM_Purge/<points>/<way>: dropping the 50 points a keyframe's culling
//   set bad. Way 0 (now) is Map::purgeBad(), which visits only the points
//   set bad; way 1 (before) walks every point for them first, as
//   purgeBad() did.
// * BM_SaveLocked/<points>/<way>: what a map save holds the SLAM lock for.
//   Way 0 (now) measures the size and encodes into a buffer allocated and
//   faulted in beforehand (untimed), the checksum left to after the lock
//   (SlamSystem::saveMap); way 1 (before) encodes into a buffer that grows
//   and sums the bytes there. Way 1 understates the former cost: the
//   allocator hands the freed buffer back from one iteration to the next,
//   where a save once a minute faults it in again.
// After the table: before / now per benchmark and size.
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_main.h"
#include "map_fixture.h"
#include "slam/data/map_file.h"

namespace {

using slam::test::MapFixture;

// Points seen by three keyframes (1000 features each at 1000 points).
MapFixture& fixture(int points) {
    static std::map<int, std::unique_ptr<MapFixture>> made;
    auto& f = made[points];
    if (!f) f = std::make_unique<MapFixture>(3, points);
    return *f;
}

void BM_Purge(benchmark::State& state) {
    MapFixture& f = fixture(static_cast<int>(state.range(0)));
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

void BM_SaveLocked(benchmark::State& state) {
    MapFixture& f = fixture(static_cast<int>(state.range(0)));
    const bool before = state.range(1) == 1;
    for (auto _ : state) {
        std::string bytes;
        if (before) {
            slam::encodeMapPayload(f.map, f.camera, f.levels, 0, bytes);
            slam::sealMap(bytes);
        } else {
            state.PauseTiming();
            const size_t guess = slam::encodedMapSize(f.map, f.camera);
            bytes.assign(guess + guess / 8 + 4096, '\0');
            state.ResumeTiming();
            benchmark::DoNotOptimize(slam::encodedMapSize(f.map, f.camera));
            slam::encodeMapPayload(f.map, f.camera, f.levels, 0, bytes);
        }
        benchmark::DoNotOptimize(bytes.data());
        state.PauseTiming();
        state.counters["MB"] = static_cast<double>(bytes.size()) / 1e6;
        bytes = {};
        state.ResumeTiming();
    }
    state.SetLabel(before ? "grow + checksum" : "sized, prefaulted");
}
BENCHMARK(BM_SaveLocked)->ArgsProduct({{20000, 200000}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    kpnslam::test::TwoWayRatioReporter reporter("now", "before");
    return kpnslam::test::runBenchmarks(argc, argv, &reporter);
}
