#include "dse/predict_command.h"

#include <cstdio>

#include "dse/calibration.h"
#include "dse/dse_config.h"
#include "dse/model_loader.h"
#include "dse/report.h"
#include "dse/results_log.h"
#include "kpn/log.h"

namespace dse {

namespace {

int fail(const kpn::Error& e) {
    KPN_LOG_ERROR("slam-dse") << e.message;
    return 1;
}

}  // namespace

int runPredict(const CliOptions& o) {
    auto config = loadDseConfig(o.configPath);
    if (!config) return fail(config.error());
    auto model = loadPerformanceModel(*config);
    if (!model) return fail(model.error());
    std::printf("# slam-dse predict: %s (service times: %s, %s)\n\n", model->platform().name.c_str(),
                model->serviceTimes().source.c_str(),
                model->serviceTimes().referenceMachine.c_str());
    if (!config->calibrationPoints.empty()) {
        std::vector<FreeParameter> free = o.noCalibrate ? std::vector<FreeParameter>{}
                                                        : config->freeParameters;
        auto cal = calibrate(*model, config->calibrationPoints, free);
        if (!cal) return fail(cal.error());
        std::printf("## Calibration against %zu points\n\n%s\n", config->calibrationPoints.size(),
                    formatCalibration(*cal).c_str());
    }
    std::vector<DesignPoint> points;
    for (const auto& c : config->explore.configurations()) {
        auto p = model->predict(c);
        if (!p) return fail(kpn::Error(p.error()).context(c.key()));
        points.push_back({c, p->fps, p->powerW});
    }
    const Analysis a = analyse(std::move(points), config->box, config->flight, config->choice,
                               config->profileNames);
    std::printf("%s", formatReport(a, *config).c_str());
    auto s = writeOutputs(a, *config, model->platform(), "predicted", o.outProfiles, o.plotPath,
                          o.csvPath);
    if (!s) return fail(s.error());
    return 0;
}

int runAnalyze(const CliOptions& o) {
    auto config = loadDseConfig(o.configPath);
    if (!config) return fail(config.error());
    auto platform = loadPlatformModel(config->platformPath);
    if (!platform) return fail(platform.error());
    auto log = ResultsLog::open(o.resultsPath);
    if (!log) return fail(log.error());
    std::vector<DesignPoint> points;
    for (const auto& r : log->records()) points.push_back(r.point);
    if (points.empty()) return fail(kpn::Error(o.resultsPath + ": no measured points"));
    const Analysis a = analyse(std::move(points), config->box, config->flight, config->choice,
                               config->profileNames);
    std::printf("# slam-dse analyze: %s (%zu measured points from %s)\n\n",
                platform->name.c_str(), a.points.size(), o.resultsPath.c_str());
    std::printf("%s", formatReport(a, *config).c_str());
    for (const auto& r : log->records())
        if (r.throttled)
            std::printf("warning: %s throttled while measured\n", r.point.config.key().c_str());
    auto s = writeOutputs(a, *config, *platform, "measured", o.outProfiles, o.plotPath, o.csvPath);
    if (!s) return fail(s.error());
    return 0;
}

}  // namespace dse
