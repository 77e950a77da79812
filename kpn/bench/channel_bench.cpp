// kpn-bench: Google Benchmark cases for channel throughput (int and pointer
// tokens) and ping-pong hand-off latency (median and tail percentiles, as
// counters), each beside boost::lockfree::spsc_queue in the same run,
// followed by a table of kpn/boost ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bench_pairs.h"

namespace {

using kpn::bench::Impl;
using kpn::bench::Token;

constexpr std::size_t kCapacity = 1024;
constexpr std::uint64_t kTokens = 1 << 20;
constexpr int kRounds = 20000;

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    const std::size_t i =
        std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())));
    return v[i];
}

void throughput(benchmark::State& state, Impl impl, Token token) {
    for (auto _ : state) {
        state.SetIterationTime(kpn::bench::throughputSeconds(impl, token, kCapacity, kTokens));
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(kTokens));
}

void pingPong(benchmark::State& state, Impl impl) {
    std::vector<double> all;
    for (auto _ : state) {
        std::vector<double> ns = kpn::bench::pingPongHandoffNs(impl, kRounds);
        double total = 0;
        for (double x : ns) total += x;
        state.SetIterationTime(total * 2e-9);
        all.insert(all.end(), ns.begin(), ns.end());
    }
    state.counters["median_ns"] = percentile(all, 0.5);
    state.counters["p90_ns"] = percentile(all, 0.9);
    state.counters["p99_ns"] = percentile(all, 0.99);
}

// Keeps every run's figures for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        // With --benchmark_repetitions the median aggregate wins over the
        // single runs.
        for (const Run& r : runs) {
            const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            if (r.run_type != Run::RT_Iteration && !median) continue;
            const std::string name = r.run_name.str();
            if (!median && medians.count(name)) continue;
            for (const char* counter : {"items_per_second", "median_ns"}) {
                auto c = r.counters.find(counter);
                if (c != r.counters.end()) figures[name] = c->second.value;
            }
            if (median) medians.insert(name);
        }
    }
    std::map<std::string, double> figures;
    std::set<std::string> medians;
};

double find(const std::map<std::string, double>& f, const std::string& prefix) {
    for (const auto& [name, value] : f) {
        if (name.rfind(prefix, 0) == 0) return value;
    }
    return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
    for (Token t : {Token::Int, Token::Pointer}) {
        for (Impl i : {Impl::KpnBlocking, Impl::KpnSpin, Impl::Boost}) {
            const std::string name = std::string("throughput/") + kpn::bench::tokenName(t) + "/" +
                                     kpn::bench::implName(i);
            benchmark::RegisterBenchmark(name.c_str(), throughput, i, t)
                ->UseManualTime()
                ->Unit(benchmark::kMillisecond);
        }
    }
    for (Impl i : {Impl::KpnBlocking, Impl::KpnSpin, Impl::Boost}) {
        const std::string name = std::string("pingpong/") + kpn::bench::implName(i);
        benchmark::RegisterBenchmark(name.c_str(), pingPong, i)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
    benchmark::Initialize(&argc, argv);
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();

    const auto& f = reporter.figures;
    std::printf(
        "\nratios (kpn / boost::lockfree::spsc_queue, same run; capacity %zu, %llu tokens)\n",
        kCapacity, static_cast<unsigned long long>(kTokens));
    for (const char* token : {"int", "pointer"}) {
        const double boost = find(f, std::string("throughput/") + token + "/boost-spsc");
        for (const char* impl : {"kpn-blocking", "kpn-spin"}) {
            const double kpn = find(f, std::string("throughput/") + token + "/" + impl);
            if (boost > 0) {
                std::printf("  throughput %-8s %-13s %8.2f Mtok/s vs %8.2f Mtok/s  ratio %.2f\n",
                            token, impl, kpn / 1e6, boost / 1e6, kpn / boost);
            }
        }
    }
    const double boostMedian = find(f, "pingpong/boost-spsc");
    for (const char* impl : {"kpn-blocking", "kpn-spin"}) {
        const double median = find(f, std::string("pingpong/") + impl);
        if (boostMedian > 0) {
            std::printf(
                "  hand-off median %-13s %8.0f ns vs %8.0f ns (boost, spinning)  ratio %.2f\n",
                impl, median, boostMedian, median / boostMedian);
        }
    }
    return 0;
}
