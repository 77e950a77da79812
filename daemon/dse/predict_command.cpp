#include "dse/predict_command.h"

#include <cstdio>
#include <string>
#include <vector>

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
        if (!cal) return fail(kpn::Error(cal.error()).context(config->file + ": key 'calibration'"));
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
    std::vector<std::string> args = {"slam-dse", "predict", "--config", o.configPath};
    if (o.noCalibrate) args.push_back("--no-calibrate");
    args.insert(args.end(), {"--out", o.outProfiles});
    const bool calibrated = !o.noCalibrate && !config->calibrationPoints.empty() &&
                            !config->freeParameters.empty();
    Provenance from{"predicted", commandLine(args),
                    std::string("expected_fps and expected_power_w are PREDICTIONS of that file's "
                                "platform\nmodel, ") +
                        (calibrated ? "its free parameters fitted to that file's calibration "
                                      "points (the\nresidual of each is in slam-dse predict's "
                                      "report), "
                                    : "uncalibrated, ") +
                        "not measurements of a board.\n`slam-dse measure` on the board, then "
                        "`slam-dse analyze --out`, replace them\nwith measured points "
                        "(docs/dse.md).\n"};
    auto s = writeOutputs(a, *config, model->platform(), from, o.outProfiles, o.plotPath,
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
    for (const auto& r : log->records()) {
        points.push_back(r.point);
        points.back().throttled = wasThrottled(r);
    }
    if (points.empty()) return fail(kpn::Error(o.resultsPath + ": no measured points"));
    ChoiceRule rule = config->choice;
    rule.allowThrottled = o.allowThrottled;
    const Analysis a = analyse(points, config->box, config->flight, rule, config->profileNames);
    std::printf("# slam-dse analyze: %s (%zu measured points from %s)\n\n",
                platform->name.c_str(), a.points.size(), o.resultsPath.c_str());
    std::printf("%s", formatReport(a, *config).c_str());
    if (a.throttled > 0) {
        std::printf("\n## Throttled while measured (%zu of %zu)\n\n", a.throttled,
                    a.points.size());
        for (const auto& r : log->records()) {
            if (!wasThrottled(r)) continue;
            const std::string why = throttleReason(r);
            std::printf("- %s: %s\n", r.point.config.key().c_str(), why.c_str());
            KPN_LOG_WARN("slam-dse") << r.point.config.key() << " throttled while measured ("
                                     << why << "): "
                                     << (o.allowThrottled ? "may be chosen (--allow-throttled)"
                                                          : "not chosen as a profile");
        }
        // What the choice would be the other way, so the effect is visible.
        ChoiceRule other = rule;
        other.allowThrottled = !rule.allowThrottled;
        const Analysis b = analyse(points, config->box, config->flight, other,
                                   config->profileNames);
        auto keys = [](const Analysis& x) {
            std::vector<std::string> k;
            for (size_t i : x.chosen) k.push_back(x.points[i].config.key());
            return k;
        };
        if (keys(a) == keys(b)) {
            std::printf("\nThe choice is the same %s --allow-throttled.\n",
                        o.allowThrottled ? "without" : "with");
        } else {
            std::printf("\n%s --allow-throttled the choice would be:", o.allowThrottled ? "Without"
                                                                                     : "With");
            for (size_t k = 0; k < b.chosen.size() && k < b.chosenNames.size(); ++k) {
                const auto& p = b.points[b.chosen[k]];
                std::printf(" %s %s%s", b.chosenNames[k].c_str(), p.config.key().c_str(),
                            p.throttled ? " (throttled)" : "");
            }
            std::printf("\n");
        }
    }
    std::vector<std::string> args = {"slam-dse", "analyze", "--config", o.configPath,
                                     "--results", o.resultsPath};
    if (o.allowThrottled) args.push_back("--allow-throttled");
    args.insert(args.end(), {"--out", o.outProfiles});
    std::string throttledNote = std::to_string(a.throttled) + " of them throttled";
    if (a.throttled > 0)
        throttledNote += o.allowThrottled ? ", allowed in the choice by --allow-throttled"
                                          : " and left out of the choice";
    Provenance from{"measured", commandLine(args),
                    "expected_fps and expected_power_w were measured on the board by\n"
                    "`slam-dse measure` (" + std::to_string(log->records().size()) +
                        " configurations in " + o.resultsPath + ", " + throttledNote + ").\n"};
    auto s = writeOutputs(a, *config, *platform, from, o.outProfiles, o.plotPath, o.csvPath);
    if (!s) return fail(s.error());
    return 0;
}

}  // namespace dse
