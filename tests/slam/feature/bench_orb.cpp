// Micro benchmark of the ORB extractor (not a test). One OpenCV thread, so
// the numbers are per core:
//   bench_orb [--benchmark_filter=Euroc] [--benchmark_repetitions=5]
// The EuRoC case reads one frame of ../shared/data (env KPNSLAM_DATA
// overrides) and is skipped when it is absent.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench_main.h"
#include "slam/feature/orb_extractor.h"
#include "synthetic_texture.h"

namespace {

namespace fs = std::filesystem;

cv::Mat eurocFrame() {
    const char* env = std::getenv("KPNSLAM_DATA");
    const fs::path root = env ? fs::path(env) : fs::path(KPNSLAM_DATA_DIR);
    const fs::path dir = root / "euroc_MH_05_difficult_seg" / "mav0" / "cam0" / "data";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return {};
    std::vector<fs::path> frames;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".png") frames.push_back(e.path());
    if (frames.empty()) return {};
    std::sort(frames.begin(), frames.end());
    return cv::imread(frames[frames.size() / 2].string(), cv::IMREAD_GRAYSCALE);
}

void run(benchmark::State& state, const cv::Mat& img) {
    slam::OrbParams params;
    params.nFeatures = static_cast<int>(state.range(0));
    const slam::OrbExtractor orb(params);
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    for (auto _ : state) {
        orb.extract(img, kps, desc);
        benchmark::DoNotOptimize(desc.data);
    }
    state.counters["features"] = static_cast<double>(kps.size());
}

void BM_OrbSynthetic752x480(benchmark::State& state) {
    run(state, slam::test::makeTexture(cv::Size(752, 480), 1));
}

void BM_OrbEuroc752x480(benchmark::State& state) {
    static const cv::Mat img = eurocFrame();
    if (img.empty()) {
        state.SkipWithError("EuRoC MH_05 frames not found under KPNSLAM_DATA");
        return;
    }
    run(state, img);
}

BENCHMARK(BM_OrbSynthetic752x480)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrbEuroc752x480)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);
    return kpnslam::test::runBenchmarks(argc, argv);
}
