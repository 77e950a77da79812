#include "dse/model_loader.h"

namespace dse {

kpn::Result<PerformanceModel> loadPerformanceModel(const DseConfig& config) {
    auto platform = loadPlatformModel(config.platformPath);
    if (!platform) return platform.error();
    auto times = loadServiceTimes(config.serviceTimesPath);
    if (!times) return times.error();
    auto mappings = loadMappings(config.mappingsPath, *platform);
    if (!mappings) return mappings.error();
    for (const auto& m : config.explore.mappings)
        if (!mappings->find(m))
            return kpn::Error(config.file + ": key 'explore.mappings': mapping '" + m +
                              "' is not in " + config.mappingsPath);
    for (const auto& [cluster, freqs] : config.explore.freqMhz) {
        const Cluster* c = platform->cluster(cluster);
        if (!c)
            return kpn::Error(config.file + ": key 'explore.freq_mhz." + cluster +
                              "': no such cluster in " + config.platformPath);
        for (int f : freqs)
            if (!platform->coreTypeOf(*c).voltsByMhz.count(f))
                return kpn::Error(config.file + ": key 'explore.freq_mhz." + cluster + "': " +
                                  std::to_string(f) + " MHz is not in the DVFS table of " +
                                  config.platformPath);
    }
    auto model = PerformanceModel::create(std::move(*platform), std::move(*times),
                                          std::move(*mappings));
    if (!model) return kpn::Error(model.error()).context(config.mappingsPath);
    return model;
}

}  // namespace dse
