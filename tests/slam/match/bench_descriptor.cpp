// Micro benchmark of the Hamming distance between ORB descriptors (not a
// test): the target's vector version against the portable word version,
// in one process, over the same rows.
//   bench_descriptor [--benchmark_repetitions=5]
// Each iteration matches 64 query rows against 2048 rows, as a matcher
// scans candidates; the "ratio" line divides the two means.
#include <cstdio>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "bench_main.h"
#include "slam/match/descriptor.h"

namespace {

constexpr int kRows = 2048, kQueries = 64;

const cv::Mat& rows() {
    static const cv::Mat m = [] {
        cv::Mat r(kRows, slam::kDescriptorBytes, CV_8U);
        cv::RNG rng(7);
        rng.fill(r, cv::RNG::UNIFORM, 0, 256);
        return r;
    }();
    return m;
}

template <int (*Distance)(const uint8_t*, const uint8_t*)>
void scan(benchmark::State& state) {
    const cv::Mat& m = rows();
    long sum = 0;
    for (auto _ : state) {
        for (int q = 0; q < kQueries; ++q) {
            const uint8_t* a = m.ptr<uint8_t>(q);
            int best = slam::kMaxDescriptorDistance;
            for (int i = 0; i < kRows; ++i) {
                const int d = Distance(a, m.ptr<uint8_t>(i));
                best = d < best && i != q ? d : best;
            }
            sum += best;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * kQueries * kRows);
}

void BM_DistanceWords(benchmark::State& state) { scan<slam::detail::descriptorDistanceWords>(state); }
void BM_DistanceTarget(benchmark::State& state) { scan<slam::descriptorDistance>(state); }

BENCHMARK(BM_DistanceWords)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistanceTarget)->Unit(benchmark::kMicrosecond);

// Prints the target/words ratio of the mean times after the table.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration && r.aggregate_name != "mean") continue;
            const double t = r.GetAdjustedRealTime();
            if (r.benchmark_name().find("Words") != std::string::npos) words_ = t;
            if (r.benchmark_name().find("Target") != std::string::npos) target_ = t;
        }
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        if (words_ > 0 && target_ > 0)
            std::printf("ratio target/words: %.3f\n", target_ / words_);
    }

private:
    double words_ = 0, target_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
    RatioReporter reporter;
    return kpnslam::test::runBenchmarks(argc, argv, &reporter);
}
