// slam-synth SCENE OUTDIR [--first N] [--count N]
// Renders a synthetic sequence (SCENE as in slam/io/synthetic_sequence.h,
// e.g. "room_loop?seed=3&blank=300-330") into OUTDIR in the EuRoC/ASL layout
// (mav0/cam0/{data.csv,data/,sensor.yaml}, mav0/state_groundtruth_estimate0/
// data.csv with T_BS = identity) plus OUTDIR/groundtruth_tum.txt.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "slam/io/asl_writer.h"
#include "slam/io/synthetic_sequence.h"
#include "slam/io/tum_trajectory.h"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: slam-synth SCENE OUTDIR [--first N] [--count N]\n"
                 "  SCENE: room_loop | room_short "
                 "[?seed=N&frames=N&distort=0|1&noise=S&light=A&blank=A-B]\n");
    return 2;
}

bool parseCount(const char* s, size_t& out) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (*s == '\0' || *end != '\0') return false;
    out = static_cast<size_t>(v);
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scene, out;
    size_t first = 0, count = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--first" || a == "--count") {
            if (i + 1 >= argc || !parseCount(argv[++i], a == "--first" ? first : count))
                return usage();
        } else if (a.rfind("--", 0) == 0 || a == "-h") {
            return usage();
        } else if (scene.empty()) {
            scene = a;
        } else if (out.empty()) {
            out = a;
        } else {
            return usage();
        }
    }
    if (out.empty()) return usage();
    if (scene.rfind("synthetic:", 0) == 0) scene = scene.substr(10);

    auto seq = slam::SyntheticSequence::open(scene);
    if (!seq) {
        std::fprintf(stderr, "slam-synth: %s\n", seq.error().message.c_str());
        return 1;
    }
    if (auto st = slam::writeAslSequence(**seq, out, first, count); !st) {
        std::fprintf(stderr, "slam-synth: %s\n", st.error().message.c_str());
        return 1;
    }
    const slam::Trajectory& gt = *(*seq)->groundTruth();
    const size_t end = count == 0 ? gt.size() : std::min(gt.size(), first + count);
    const slam::Trajectory part(gt.begin() + static_cast<std::ptrdiff_t>(first),
                                gt.begin() + static_cast<std::ptrdiff_t>(end));
    const std::string tum = (std::filesystem::path(out) / "groundtruth_tum.txt").string();
    if (auto st = slam::writeTumTrajectory(tum, part); !st) {
        std::fprintf(stderr, "slam-synth: %s\n", st.error().message.c_str());
        return 1;
    }
    std::printf("%s: wrote %zu frames to %s\n", (*seq)->name().c_str(), part.size(), out.c_str());
    return 0;
}
