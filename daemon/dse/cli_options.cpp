#include "dse/cli_options.h"

#include <cstdlib>

namespace dse {

const char* cliUsage() {
    return "usage: slam-dse predict --config FILE [--out PROFILES.yaml] [--plot FIG.svg]\n"
           "                        [--csv POINTS.csv] [--no-calibrate]\n"
           "       slam-dse measure --config FILE --results RESULTS.jsonl [--out ...] [--plot ...]\n"
           "                        [--csv ...] [--sysfs-root DIR] [--warmup S] [--duration S]\n"
           "                        [--no-pin] [--dry-run] [--allow-throttled]\n"
           "       slam-dse analyze --config FILE --results RESULTS.jsonl [--out ...] [--plot ...]\n"
           "                        [--csv ...] [--allow-throttled]\n"
           "\n"
           "Configurations measured throttled (frequency read back below the one asked for)\n"
           "are listed but left out of the Pareto front and the profile choice;\n"
           "--allow-throttled lets them be chosen.\n";
}

namespace {

kpn::Result<double> parseSeconds(const std::string& flag, const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !(d >= 0.0))
        return kpn::Error(flag + ": expected seconds >= 0, got '" + v + "'");
    return d;
}

}  // namespace

kpn::Result<CliOptions> parseCli(int argc, char** argv) {
    CliOptions o;
    if (argc < 2) return kpn::Error("missing command");
    o.command = argv[1];
    if (o.command != "predict" && o.command != "measure" && o.command != "analyze")
        return kpn::Error("unknown command '" + o.command + "'");
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> kpn::Result<std::string> {
            if (i + 1 >= argc) return kpn::Error(a + ": missing value");
            return std::string(argv[++i]);
        };
        std::string* text = nullptr;
        if (a == "--config") text = &o.configPath;
        else if (a == "--out") text = &o.outProfiles;
        else if (a == "--plot") text = &o.plotPath;
        else if (a == "--csv") text = &o.csvPath;
        else if (a == "--results") text = &o.resultsPath;
        if (text) {
            auto v = value();
            if (!v) return v.error();
            *text = *v;
        } else if (a == "--sysfs-root") {
            auto v = value();
            if (!v) return v.error();
            o.sysfsRoot = *v;
        } else if (a == "--warmup" || a == "--duration") {
            auto v = value();
            if (!v) return v.error();
            auto s = parseSeconds(a, *v);
            if (!s) return s.error();
            (a == "--warmup" ? o.warmupS : o.durationS) = *s;
        } else if (a == "--no-calibrate") {
            o.noCalibrate = true;
        } else if (a == "--no-pin") {
            o.noPin = true;
        } else if (a == "--dry-run") {
            o.dryRun = true;
        } else if (a == "--allow-throttled") {
            o.allowThrottled = true;
        } else {
            return kpn::Error("unknown option '" + a + "'");
        }
    }
    if (o.configPath.empty()) return kpn::Error("--config is required");
    if (o.command == "predict" && o.allowThrottled)
        return kpn::Error("--allow-throttled: only for measure and analyze (predicted points "
                          "are never throttled)");
    if (o.command != "predict" && o.resultsPath.empty())
        return kpn::Error(o.command + ": --results is required");
    return o;
}

}  // namespace dse
