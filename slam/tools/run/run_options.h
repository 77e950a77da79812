#pragma once
// Command line of slam-run, parsed once into a plain struct.

#include <optional>
#include <string>

#include "kpn/result.h"

namespace slam::run {

struct RunOptions {
    std::string sequence = "synthetic:room_loop";
    std::optional<std::string> settings;  // ORB-SLAM2 YAML settings file
    std::optional<int> features;          // overrides ORBextractor.nFeatures
    bool paced = false;                   // feed frames at the camera rate
    std::string outDir;                   // default: out/<sequence name>
    bool plot = true;
    bool progress = true;
    bool verbose = false;            // debug log of every stage on stderr
    long firstFrame = 0;   // frames before it are not fed
    long maxFrames = -1;   // counted from firstFrame
    std::optional<std::string> loadMap;  // start in this saved map
    std::optional<std::string> saveMap;  // write the final map here
    bool localiseOnly = false;           // track in loadMap, never map
    long maxKeyFrames = 0;               // SlamConfig::maxKeyFrames (0: no bound)
    std::optional<int> keyframeGap;  // minimum frames between keyframes
    std::optional<float> refRatio;  // TrackingParams::refRatio
    std::optional<int> baLagFrames;  // SlamConfig::baLagFrames
    bool bowTriangulation = false;   // LocalMappingParams::bowTriangulation
    bool globalBa = true;            // global bundle adjustment after loops
    int baEveryKeyFrames = 1;        // LocalMappingParams::baEveryKeyFrames
    unsigned long long seed = 0;
    std::optional<std::string> vocabulary;  // default: slam::defaultVocabularyPath()
    bool loopClosing = true;                // false: no vocabulary, no loops
    bool help = false;
};

kpn::Result<RunOptions> parseRunOptions(int argc, char** argv);
const char* runUsage();

}  // namespace slam::run
