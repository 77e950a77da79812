#include "run_options.h"

#include <cstdlib>
#include <string_view>

#include "slam/module/tracking.h"

namespace slam::run {

const char* runUsage() {
    return "usage: slam-run [SEQUENCE] [options]\n"
           "  SEQUENCE            EuRoC/ASL or KITTI folder, or synthetic:<scene>[?seed=N]\n"
           "                      (default synthetic:room_loop, rendered on the fly)\n"
           "  --settings FILE     ORB-SLAM2 YAML settings (camera and ORBextractor.*)\n"
           "  --features N        ORB features per frame (overrides the settings)\n"
           "  --paced             feed frames at the camera rate (default: as fast as possible)\n"
           "  --out DIR           output folder (default out/<sequence>)\n"
           "  --first-frame N     start at frame N of the sequence (default 0)\n"
           "  --max-frames N      stop after N frames\n"
           "  --load-map FILE     start in a map saved by --save-map (or slamd) instead of an\n"
           "                      empty one: tracking relocalises in it, and the trajectory\n"
           "                      is in its coordinates\n"
           "  --save-map FILE     write the final map (kpnslam's binary map format)\n"
           "  --localise-only     with --load-map: track and relocalise in that map without\n"
           "                      mapping (no keyframes, the map stays as loaded)\n"
           "  --max-keyframes N   bound the map: at N keyframes it is not extended any\n"
           "                      more, tracking goes on in it (default 0: no bound)\n"
           "  --keyframe-gap N    at least N frames between keyframes (default: mapping\n"
           "                      counts as busy for 0.1 s after one, 3 at 20 Hz, 2 at 10 Hz)\n"
           "  --ref-ratio R       a keyframe when tracking keeps fewer than R of the\n"
           "                      reference keyframe's points (default 0.9, ORB-SLAM2's\n"
           "                      monocular thRefRatio); 0.75 measured about 2.4x less\n"
           "                      CPU on MH05, similar ATE, worse on slow close-range\n"
           "                      scenes (docs/determinism.md)\n"
           "  --ba-lag N          frames between a keyframe and its local bundle adjustment\n"
           "                      entering the map (default 2): the window mapping replicas\n"
           "                      solve it in while tracking goes on\n"
           "  --ba-every N        local bundle adjustment for every N-th keyframe only\n"
           "                      (default 1): about a third less CPU at N=2, less accurate\n"
           "  --bow-triangulation triangulation candidates from vocabulary nodes: about 3x\n"
           "                      faster mapping, less accurate with the shipped vocabulary\n"
           "  --seed N            RANSAC seed (default 0)\n"
           "  --vocabulary FILE   BoW vocabulary for relocalisation and loop closing\n"
           "                      (default $KPNSLAM_VOCABULARY, else the shipped one)\n"
           "  --no-loop-closing   run without a vocabulary: no loops closed, relocalisation\n"
           "                      only against the most recent keyframes\n"
           "  --no-global-ba      close loops with the pose graph only, without the global\n"
           "                      bundle adjustment that follows it\n"
           "  --no-plot           do not draw the trajectory image\n"
           "  --quiet             no progress bar\n"
           "  --verbose           debug log of every stage (initialisation attempts, bundle\n"
           "                      adjustments with their timings, loops) on stderr\n";
}

kpn::Result<RunOptions> parseRunOptions(int argc, char** argv) {
    RunOptions o;
    bool positional = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        auto value = [&](const char* name) -> kpn::Result<std::string> {
            if (i + 1 >= argc) return kpn::Error(std::string("option ") + name + " needs a value");
            return std::string(argv[++i]);
        };
        auto number = [&](const char* name) -> kpn::Result<long long> {
            auto v = value(name);
            if (!v) return v.error();
            char* end = nullptr;
            const long long n = std::strtoll(v->c_str(), &end, 10);
            if (end == v->c_str() || *end != '\0' || n < 0)
                return kpn::Error(std::string("option ") + name + ": expected a non-negative integer, got '" + *v + "'");
            return n;
        };
        if (a == "-h" || a == "--help") {
            o.help = true;
        } else if (a == "--settings") {
            auto v = value("--settings");
            if (!v) return v.error();
            o.settings = *v;
        } else if (a == "--features") {
            auto n = number("--features");
            if (!n) return n.error();
            if (*n < 100) return kpn::Error("option --features: expected at least 100");
            o.features = static_cast<int>(*n);
        } else if (a == "--paced") {
            o.paced = true;
        } else if (a == "--unpaced") {
            o.paced = false;
        } else if (a == "--out") {
            auto v = value("--out");
            if (!v) return v.error();
            o.outDir = *v;
        } else if (a == "--max-frames") {
            auto n = number("--max-frames");
            if (!n) return n.error();
            o.maxFrames = static_cast<long>(*n);
        } else if (a == "--first-frame") {
            auto n = number("--first-frame");
            if (!n) return n.error();
            o.firstFrame = static_cast<long>(*n);
        } else if (a == "--load-map" || a == "--save-map") {
            auto v = value(a == "--load-map" ? "--load-map" : "--save-map");
            if (!v) return v.error();
            (a == "--load-map" ? o.loadMap : o.saveMap) = *v;
        } else if (a == "--localise-only") {
            o.localiseOnly = true;
        } else if (a == "--max-keyframes") {
            auto n = number("--max-keyframes");
            if (!n) return n.error();
            if (*n != 0 && *n < slam::kMinMapKeyFrames)
                return kpn::Error("option --max-keyframes: expected 0 (no bound) or at least " +
                                  std::to_string(slam::kMinMapKeyFrames));
            o.maxKeyFrames = static_cast<long>(*n);
        } else if (a == "--bow-triangulation") {
            o.bowTriangulation = true;
        } else if (a == "--keyframe-gap") {
            auto n = number("--keyframe-gap");
            if (!n) return n.error();
            o.keyframeGap = static_cast<int>(*n);
        } else if (a == "--ref-ratio") {
            auto v = value("--ref-ratio");
            if (!v) return v.error();
            char* end = nullptr;
            const double r = std::strtod(v->c_str(), &end);
            if (end == v->c_str() || *end != '\0' || !slam::validRefRatio(r))
                return kpn::Error("option --ref-ratio: expected a number in [0.05, 1], got '" + *v + "'");
            o.refRatio = static_cast<float>(r);
        } else if (a == "--ba-lag") {
            auto n = number("--ba-lag");
            if (!n) return n.error();
            if (*n > 1000) return kpn::Error("option --ba-lag: expected at most 1000 frames");
            o.baLagFrames = static_cast<int>(*n);
        } else if (a == "--seed") {
            auto n = number("--seed");
            if (!n) return n.error();
            o.seed = static_cast<unsigned long long>(*n);
        } else if (a == "--vocabulary") {
            auto v = value("--vocabulary");
            if (!v) return v.error();
            o.vocabulary = *v;
        } else if (a == "--no-loop-closing") {
            o.loopClosing = false;
        } else if (a == "--no-global-ba") {
            o.globalBa = false;
        } else if (a == "--ba-every") {
            auto n = number("--ba-every");
            if (!n) return n.error();
            if (*n < 1) return kpn::Error("--ba-every needs a count of at least 1");
            o.baEveryKeyFrames = static_cast<int>(*n);
        } else if (a == "--no-plot") {
            o.plot = false;
        } else if (a == "--quiet") {
            o.progress = false;
        } else if (a == "--verbose") {
            o.verbose = true;
        } else if (!a.empty() && a[0] == '-') {
            return kpn::Error("unknown option '" + std::string(a) + "'");
        } else if (!positional) {
            o.sequence = std::string(a);
            positional = true;
        } else {
            return kpn::Error("unexpected argument '" + std::string(a) + "'");
        }
    }
    if (o.localiseOnly && !o.loadMap) return kpn::Error("option --localise-only needs --load-map: a map to localise in");
    return o;
}

}  // namespace slam::run
