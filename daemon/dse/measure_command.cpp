#include "dse/measure_command.h"

#include <cstdio>

#include "dse/board_monitor.h"
#include "dse/burn_workload.h"
#include "dse/dse_config.h"
#include "dse/mapping_set.h"
#include "dse/measure_runner.h"
#include "dse/power_source.h"
#include "dse/predict_command.h"
#include "dse/results_log.h"
#include "dse/service_times.h"
#include "kpn/log.h"

namespace dse {

namespace {

int fail(const kpn::Error& e) {
    KPN_LOG_ERROR("slam-dse") << e.message;
    return 1;
}

}  // namespace

int runMeasure(const CliOptions& o) {
    auto config = loadDseConfig(o.configPath);
    if (!config) return fail(config.error());
    MeasureConfig m = config->measure;
    if (o.sysfsRoot) m.sysfsRoot = *o.sysfsRoot;
    if (o.warmupS) m.warmupS = *o.warmupS;
    if (o.durationS) m.durationS = *o.durationS;
    if (o.noPin) m.workload.pin = false;
    if (m.power.type.empty())
        return fail(kpn::Error(config->file + ": key 'measure.power': missing"));

    auto platform = loadPlatformModel(config->platformPath);
    if (!platform) return fail(platform.error());
    auto times = loadServiceTimes(config->serviceTimesPath);
    if (!times) return fail(times.error());
    auto mappings = loadMappings(config->mappingsPath, *platform);
    if (!mappings) return fail(mappings.error());
    auto log = ResultsLog::open(o.resultsPath);
    if (!log) return fail(log.error());

    const auto configs = config->explore.configurations();
    int todo = 0;
    for (const auto& c : configs) todo += log->contains(c.key()) ? 0 : 1;
    KPN_LOG_INFO("slam-dse") << configs.size() << " configurations, " << configs.size() - todo
                             << " already in " << o.resultsPath << ", " << todo << " to measure ("
                             << m.warmupS << " s warm-up + " << m.durationS << " s each)";
    if (o.dryRun) {
        for (const auto& c : configs)
            if (!log->contains(c.key())) std::printf("would measure %s\n", c.key().c_str());
        return 0;
    }
    for (const auto& c : configs)
        if (!mappings->find(c.mapping))
            return fail(kpn::Error(config->file + ": key 'explore.mappings': mapping '" +
                                   c.mapping + "' is not in " + config->mappingsPath));

    auto power = makePowerSource(m.power);
    if (!power) return fail(power.error());
    auto applier = makeConfigurationApplier(m.sysfsRoot, *platform);
    BoardMonitor monitor(m.sysfsRoot, *platform, m.thermalZones);
    BurnWorkload workload(*times, m.workload);
    MeasureRunner runner(*applier, **power, workload, monitor, *mappings,
                         {m.warmupS, m.durationS, m.sampleIntervalS});
    auto measured = runner.run(configs, *log);
    if (!measured) return fail(measured.error());
    KPN_LOG_INFO("slam-dse") << "measured " << *measured << " configurations into "
                             << o.resultsPath;
    return runAnalyze(o);
}

}  // namespace dse
