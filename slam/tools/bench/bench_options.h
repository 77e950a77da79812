#pragma once
// Command line of slam-bench, parsed once into a plain struct.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace slambench {

struct BenchOptions {
    std::string sequence = "synthetic:room_loop";
    std::vector<std::string> configs;  // --config, after map1..3
    std::string configDir;             // map1..3 come from <configDir>/kpn/
    int features = 0;                  // 0: the sequence's settings
    bool paced = false;
    bool fold = true;  // --strict: false
    size_t maxFrames = 0;
    std::string vocabularyPath;  // empty: slam::defaultVocabularyPath()
    std::string serviceTimes;    // write the sequential run's costs for slam-dse
    double referenceCapacity = 0;
    bool sequentialOnly = false;
    bool loopClosing = true;
    bool keepCoresAwake = false;
    std::optional<int> baLagFrames;  // SlamConfig::baLagFrames
    std::optional<int> keyframeGap;  // TrackingParams::minFramesBetweenKeyFrames
    std::optional<float> refRatio;   // TrackingParams::refRatio
    std::string localiseIn;          // every mode localises in this saved map, without mapping
    bool help = false;
};

// `configDir` is the default of --config-dir. Errors name the option.
kpn::Result<BenchOptions> parseBenchOptions(int argc, char** argv, std::string configDir);
const char* benchUsage();

}  // namespace slambench
