#pragma once
// Command line of slam-dse: `slam-dse <predict|measure|analyze> --config FILE
// [options]`. Parsed once into a plain struct.

#include <optional>
#include <string>

#include "kpn/result.h"

namespace dse {

struct CliOptions {
    std::string command;
    std::string configPath;
    std::string outProfiles;  // --out: profiles in format v1
    std::string plotPath;     // --plot: SVG
    std::string csvPath;      // --csv: every point
    std::string resultsPath;  // --results: measure's JSONL log
    std::optional<std::string> sysfsRoot;
    std::optional<double> warmupS;
    std::optional<double> durationS;
    bool noCalibrate = false;
    bool noPin = false;
    bool dryRun = false;
    bool allowThrottled = false;  // measure/analyze: throttled points may become profiles
};

kpn::Result<CliOptions> parseCli(int argc, char** argv);
const char* cliUsage();

}  // namespace dse
