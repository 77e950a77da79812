#include "bench_options.h"

#include <cstdlib>

#include "slam/module/tracking.h"

namespace slambench {

const char* benchUsage() {
    return "usage: slam-bench [SEQUENCE] [--config FILE]... [--config-dir DIR] [--features N]\n"
           "                  [--paced] [--strict] [--max-frames N] [--vocabulary FILE]\n"
           "                  [--no-loop-closing] [--service-times FILE --reference-capacity C]\n"
           "                  [--sequential-only] [--ba-lag N] [--keyframe-gap N] [--ref-ratio R]\n"
           "                  [--keep-cores-awake] [--localise-in MAP]\n"
           "  runs the sequential baseline, map1, map2, map3 (from DIR/kpn) and each --config FILE\n"
           "  --localise-in MAP   every mode starts in MAP (saved by slam-run --save-map or slamd)\n"
           "                      and only localises in it: tracking without mapping\n"
           "  --keep-cores-awake  every mode beside one idle-priority (SCHED_IDLE) spinner per\n"
           "                      allowed core, whose CPU is not counted: shows what cores going\n"
           "                      idle between hand-offs cost the network here\n";
}

kpn::Result<BenchOptions> parseBenchOptions(int argc, char** argv, std::string configDir) {
    BenchOptions opt;
    opt.configDir = std::move(configDir);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        if (a == "-h" || a == "--help") {
            opt.help = true;
        } else if (a == "--config") {
            const char* v = val();
            if (!v) return kpn::Error("--config needs a file");
            opt.configs.push_back(v);
        } else if (a == "--config-dir") {
            const char* v = val();
            if (!v) return kpn::Error("--config-dir needs a folder");
            opt.configDir = v;
        } else if (a == "--features") {
            const char* v = val();
            if (!v || std::atoi(v) < 100) return kpn::Error("--features needs a number >= 100");
            opt.features = std::atoi(v);
        } else if (a == "--max-frames") {
            const char* v = val();
            if (!v || std::atol(v) <= 0) return kpn::Error("--max-frames needs a positive number");
            opt.maxFrames = static_cast<size_t>(std::atol(v));
        } else if (a == "--paced") {
            opt.paced = true;
        } else if (a == "--vocabulary") {
            const char* v = val();
            if (!v) return kpn::Error("--vocabulary needs a file");
            opt.vocabularyPath = v;
        } else if (a == "--service-times") {
            const char* v = val();
            if (!v) return kpn::Error("--service-times needs a file");
            opt.serviceTimes = v;
        } else if (a == "--reference-capacity") {
            const char* v = val();
            if (!v || std::atof(v) < 1) return kpn::Error("--reference-capacity needs a number >= 1");
            opt.referenceCapacity = std::atof(v);
        } else if (a == "--ba-lag" || a == "--keyframe-gap") {
            const char* v = val();
            char* end = nullptr;
            const long n = v ? std::strtol(v, &end, 10) : -1;
            if (!v || *end != '\0' || n < 0 || n > 1000)
                return kpn::Error(a + " needs a number of frames from 0 to 1000");
            (a == "--ba-lag" ? opt.baLagFrames : opt.keyframeGap) = static_cast<int>(n);
        } else if (a == "--ref-ratio") {
            const char* v = val();
            char* end = nullptr;
            const double r = v ? std::strtod(v, &end) : -1.0;
            if (!v || end == v || *end != '\0' || !slam::validRefRatio(r))
                return kpn::Error("--ref-ratio needs a number in [0.05, 1]");
            opt.refRatio = static_cast<float>(r);
        } else if (a == "--localise-in") {
            const char* v = val();
            if (!v) return kpn::Error("--localise-in needs a map file");
            opt.localiseIn = v;
        } else if (a == "--sequential-only") {
            opt.sequentialOnly = true;
        } else if (a == "--no-loop-closing") {
            opt.loopClosing = false;
        } else if (a == "--keep-cores-awake") {
            opt.keepCoresAwake = true;
        } else if (a == "--strict") {
            opt.fold = false;
        } else if (!a.empty() && a[0] == '-') {
            return kpn::Error("unknown option " + a);
        } else {
            opt.sequence = a;
        }
    }
    if (!opt.serviceTimes.empty() && opt.referenceCapacity < 1)
        return kpn::Error("--service-times needs --reference-capacity: this core's capacity on the platform's scale");
    return opt;
}

}  // namespace slambench
