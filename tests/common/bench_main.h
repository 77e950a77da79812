#pragma once
// Google Benchmark's start-up for the micro benchmarks: parse the flags
// (an unknown one is an error), run every selected benchmark through
// `reporter` (the console's when null), shut down. A reporter that prints
// ratios after the table does so in its Finalize().

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

namespace kpnslam::test {

// For benchmarks whose last argument picks one of two ways of doing the
// same work (0 and 1): after the table, per benchmark and other arguments,
// the CPU time of each way and way 1 / way 0, all measured in this process.
class TwoWayRatioReporter : public benchmark::ConsoleReporter {
public:
    TwoWayRatioReporter(std::string way0, std::string way1) : names_{std::move(way0), std::move(way1)} {}

    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& r : runs) {
            if (r.run_type != Run::RT_Iteration || r.repetition_index > 0) continue;
            const std::string& args = r.run_name.args;  // "<other arguments>/<way>"
            const size_t cut = args.rfind('/');
            if (cut == std::string::npos) continue;
            const int way = args.substr(cut + 1) == "1" ? 1 : 0;
            times_[r.run_name.function_name + "/" + args.substr(0, cut)][way] = r.GetAdjustedCPUTime();
        }
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        const std::string ratio = names_[1] + " / " + names_[0];
        std::printf("\n%-28s %14s %14s %14s\n", "benchmark/arguments", names_[0].c_str(), names_[1].c_str(),
                    ratio.c_str());
        for (const auto& [key, t] : times_)
            if (t[0] > 0 && t[1] > 0) std::printf("%-28s %14.3f %14.3f %14.2f\n", key.c_str(), t[0], t[1], t[1] / t[0]);
    }

private:
    std::string names_[2];
    std::map<std::string, double[2]> times_;
};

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
