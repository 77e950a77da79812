// Fuzz target: the files slam-dse reads. The first byte picks the reader,
// the rest is the file: 0 the DSE configuration (loadDseConfig), 1 a
// platform model (loadPlatformModel), 2 service times (loadServiceTimes),
// 3 mappings (loadMappings, against the shipped XU4 platform), 4 a
// measurement log (ResultsLog::open). Oracle: an error naming the file, or
// values the exploration can use: an explored space within its bound that
// configurations() lists in full, core types for every cluster with finite
// power over their DVFS tables, finite non-negative service times, CPUs of
// the platform, records with finite figures.

#include <cmath>
#include <cstdint>
#include <string>

#include "dse/dse_config.h"
#include "dse/mapping_set.h"
#include "dse/platform_model.h"
#include "dse/results_log.h"
#include "dse/service_times.h"
#include "fuzz_check.h"

namespace {

void checkConfig(const dse::DseConfig& c) {
    long long expected = static_cast<long long>(c.explore.mappings.size());
    for (const auto& [cluster, freqs] : c.explore.freqMhz) expected *= static_cast<long long>(freqs.size());
    FUZZ_CHECK(expected <= dse::kMaxExploreConfigurations, "an explored space beyond its bound");
    const auto configs = c.explore.configurations();
    FUZZ_CHECK(static_cast<long long>(configs.size()) == expected, "configurations() lists another count");
    for (const auto& cfg : configs) (void)cfg.key();
}

void checkPlatform(const dse::PlatformModel& p) {
    FUZZ_CHECK(std::isfinite(p.staticPowerW), "a static power that is not finite");
    for (const auto& cluster : p.clusters) {
        FUZZ_CHECK(p.coreTypes.count(cluster.coreType) == 1, "a cluster of an unknown core type");
        const dse::CoreType& type = p.coreTypeOf(cluster);
        FUZZ_CHECK(std::isfinite(type.capacity) && type.capacity > 0, "a capacity that is not positive");
        for (const auto& [mhz, volts] : type.voltsByMhz) {
            auto w = type.busyPowerW(mhz);
            if (w) FUZZ_CHECK(std::isfinite(*w), "a busy power that is not finite");
        }
        for (int cpu : cluster.cpus) FUZZ_CHECK(p.clusterOfCpu(cpu) != nullptr, "a cluster's CPU not found");
    }
}

void checkTimes(const dse::ServiceTimes& t) {
    FUZZ_CHECK(std::isfinite(t.keyframeRatio) && t.keyframeRatio >= 0, "a keyframe ratio that is not usable");
    for (const auto& [name, cost] : t.processes) {
        const double ms = t.averageMsPerFrame(cost);
        FUZZ_CHECK(std::isfinite(ms) && ms >= 0, "a service time that is not usable");
    }
}

void checkRecords(const dse::ResultsLog& log) {
    for (const auto& r : log.records()) {
        FUZZ_CHECK(std::isfinite(r.point.fps) && std::isfinite(r.point.powerW), "a record that is not finite");
        (void)dse::throttleReason(r);
    }
}

const dse::PlatformModel& shippedPlatform() {
    static const dse::PlatformModel p = [] {
        auto m = dse::loadPlatformModel(KPNSLAM_CONFIG_DIR "/platforms/odroid-xu4.yaml");
        FUZZ_CHECK(m, "the shipped platform model does not load");
        return *m;
    }();
    return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    static const char* const kExtension[] = {".yaml", ".yaml", ".yaml", ".yaml", ".jsonl"};
    const int reader = data[0] % 5;
    const InputFile file(data + 1, size - 1, kExtension[reader]);
    const std::string& path = file.path();
    switch (reader) {
        case 0: {
            auto c = dse::loadDseConfig(path);
            if (!refusedNaming(c, path)) checkConfig(*c);
            break;
        }
        case 1: {
            auto p = dse::loadPlatformModel(path);
            if (!refusedNaming(p, path)) checkPlatform(*p);
            break;
        }
        case 2: {
            auto t = dse::loadServiceTimes(path);
            if (!refusedNaming(t, path)) checkTimes(*t);
            break;
        }
        case 3: {
            const dse::PlatformModel& platform = shippedPlatform();
            auto m = dse::loadMappings(path, platform);
            if (!refusedNaming(m, path))
                for (const auto& [name, mapping] : m->mappings)
                    for (const auto& inst : mapping.instances) {
                        FUZZ_CHECK(platform.clusterOfCpu(inst.cpu) != nullptr, "a CPU the platform lacks");
                        FUZZ_CHECK(mapping.replicas(inst.process) >= 1, "a process without replicas");
                    }
            break;
        }
        default: {
            auto log = dse::ResultsLog::open(path);
            if (!refusedNaming(log, path)) checkRecords(*log);
            break;
        }
    }
    return 0;
}
