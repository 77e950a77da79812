#include "dse/measure_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "kpn/log.h"

namespace dse {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

MeasureRunner::MeasureRunner(ConfigurationApplier& applier, PowerSource& power, Workload& workload,
                             const BoardMonitor& monitor, const MappingSet& mappings,
                             MeasureTiming timing)
    : applier_(applier),
      power_(power),
      workload_(workload),
      monitor_(monitor),
      mappings_(mappings),
      timing_(timing) {}

kpn::Result<int> MeasureRunner::run(const std::vector<Configuration>& configs, ResultsLog& log) {
    int measured = 0;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Configuration& c = configs[i];
        if (log.contains(c.key())) continue;
        KPN_LOG_INFO("slam-dse") << "measuring " << c.key() << " (" << i + 1 << "/"
                                 << configs.size() << ")";
        auto r = measureOne(c);
        if (!r) return kpn::Error(r.error()).context(c.key());
        if (r->throttled)
            KPN_LOG_WARN("slam-dse") << c.key() << ": throttled (" << throttleReason(*r)
                                     << "); not chosen as a profile without --allow-throttled";
        if (auto s = log.append(*r); !s) return s.error();
        ++measured;
    }
    return measured;
}

kpn::Result<MeasuredRecord> MeasureRunner::measureOne(const Configuration& config) {
    const Mapping* mapping = mappings_.find(config.mapping);
    if (!mapping) return kpn::Error("unknown mapping '" + config.mapping + "'");
    MeasuredRecord rec;
    rec.point.config = config;
    for (const auto& [cluster, mhz] : config.freqMhz)
        rec.targetKhz[cluster] = static_cast<long long>(mhz) * 1000;
    if (auto s = applier_.apply(*mapping, rec.targetKhz); !s) return s.error();

    std::atomic<long long> frames{0};
    if (auto s = workload_.start(*mapping, [&frames] { frames.fetch_add(1); }); !s)
        return s.error();
    std::this_thread::sleep_for(std::chrono::duration<double>(timing_.warmupS));

    const long long framesAtStart = frames.load();
    const Clock::time_point t0 = Clock::now();
    double powerSum = 0.0;
    rec.minCurKhz = rec.targetKhz;
    kpn::Error failure;
    bool failed = false;
    for (int k = 0;; ++k) {
        auto w = power_.readWatts();
        auto b = monitor_.sample();
        if (!w || !b) {
            failure = !w ? w.error() : b.error();
            failed = true;
            break;
        }
        powerSum += *w;
        ++rec.powerSamples;
        for (const auto& [cluster, khz] : b->curKhz)
            rec.minCurKhz[cluster] = std::min(rec.minCurKhz[cluster], khz);
        rec.maxTempC = std::max(rec.maxTempC, b->maxTempC);
        // Sample on a fixed grid from t0 so the count does not drift.
        const double nextAt = (k + 1) * timing_.sampleIntervalS;
        if (nextAt >= timing_.durationS) break;
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(nextAt)));
    }
    if (!failed) {
        const double remaining = timing_.durationS - secondsSince(t0);
        if (remaining > 0) std::this_thread::sleep_for(std::chrono::duration<double>(remaining));
    }
    rec.durationS = secondsSince(t0);
    rec.frames = frames.load() - framesAtStart;
    workload_.stop();
    if (failed) return failure;
    rec.point.fps = static_cast<double>(rec.frames) / rec.durationS;
    rec.point.powerW = powerSum / rec.powerSamples;
    for (const auto& [cluster, khz] : rec.targetKhz)
        rec.throttled = rec.throttled || rec.minCurKhz[cluster] < khz;
    return rec;
}

}  // namespace dse
