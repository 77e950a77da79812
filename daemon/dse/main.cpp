// slam-dse: design-space exploration of the SLAM's mappings and frequencies
// (docs/dse.md). Tables go to stdout; diagnostics to stderr through kpn::log.

#include <cstdio>
#include <string>

#include "dse/cli_options.h"
#include "dse/measure_command.h"
#include "dse/predict_command.h"
#include "kpn/allocator.h"
#include "kpn/log.h"

int main(int argc, char** argv) {
    if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
                      std::string(argv[1]) == "help")) {
        std::printf("%s", dse::cliUsage());
        return 0;
    }
    auto options = dse::parseCli(argc, argv);
    if (!options) {
        KPN_LOG_ERROR("slam-dse") << options.error().message;
        std::fprintf(stderr, "%s", dse::cliUsage());
        return 2;
    }
    if (options->command == "predict") return dse::runPredict(*options);
    if (options->command == "analyze") return dse::runAnalyze(*options);
    // Measured runs keep the large buffers of one keyframe for the next, as
    // slamd does (kpn/allocator.h).
    kpn::applyAllocatorPolicyOrWarn("slam-dse");
    return dse::runMeasure(*options);
}
