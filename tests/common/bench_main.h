#pragma once
// Google Benchmark's start-up for the micro benchmarks: parse the flags
// (an unknown one is an error), run every selected benchmark through
// `reporter` (the console's when null), shut down. A reporter that prints
// ratios after the table does so in its Finalize().

#include <benchmark/benchmark.h>

namespace kpnslam::test {

inline int runBenchmarks(int argc, char** argv, benchmark::BenchmarkReporter* reporter = nullptr) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    if (reporter)
        benchmark::RunSpecifiedBenchmarks(reporter);
    else
        benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

}  // namespace kpnslam::test
