// slam-ate EST.txt GT [--cam sensor.yaml] [--se3] [--max-dt S] [--save ALIGNED.txt]
//          [--plot PLOT.png]
// ATE of a TUM-format estimate against ground truth, computed as the
// reference tools/ate.py does (same association, alignment and statistics,
// same first three output lines) plus the coverage of the ground-truth
// frames. GT is an EuRoC state_groundtruth_estimate0/data.csv or TUM file
// (as for ate.py), or a sequence (folder or synthetic:<scene>), whose camera
// ground truth and frame stamps are then used.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "slam/io/asl_sensor.h"
#include "slam/io/ate.h"
#include "slam/io/sequence.h"
#include "slam/io/trajectory_plot.h"
#include "slam/io/tum_trajectory.h"

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: slam-ate EST.txt GT [--cam sensor.yaml] [--se3] [--max-dt S] "
                 "[--save ALIGNED.txt] [--plot PLOT.png]\n"
                 "  GT: EuRoC ground-truth CSV, TUM file, sequence folder or synthetic:<scene>\n");
    return 2;
}

int fail(const kpn::Error& e) {
    std::fprintf(stderr, "slam-ate: %s\n", e.message.c_str());
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> positional;
    slam::AteOptions options;
    std::string cam, save, plot;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        if (a == "--se3") {
            options.withScale = false;
        } else if (a == "--max-dt" || a == "--cam" || a == "--save" || a == "--plot") {
            const char* v = value();
            if (!v) return usage();
            if (a == "--max-dt") {
                char* end = nullptr;
                options.maxDt = std::strtod(v, &end);
                if (*end != '\0' || !(options.maxDt > 0))
                    return fail(kpn::Error("--max-dt: expected seconds > 0"));
            } else {
                (a == "--cam" ? cam : a == "--save" ? save : plot) = v;
            }
        } else if (a == "-h" || a == "--help") {
            return usage();
        } else if (a.rfind("--", 0) == 0) {
            std::fprintf(stderr, "slam-ate: unknown option %s\n", a.c_str());
            return usage();
        } else {
            positional.push_back(a);
        }
    }
    if (positional.size() != 2) return usage();

    std::error_code ec;
    if (!std::filesystem::exists(positional[0], ec) ||
        std::filesystem::file_size(positional[0], ec) == 0) {
        std::printf("no estimated poses (%s missing or empty)\n", positional[0].c_str());
        return 1;
    }
    auto estimate = slam::readTumTrajectory(positional[0]);
    if (!estimate) return fail(estimate.error());

    slam::Trajectory groundTruth;
    std::vector<double> frames;
    const std::string& gtPath = positional[1];
    if (gtPath.rfind("synthetic:", 0) == 0 || std::filesystem::is_directory(gtPath, ec)) {
        auto seq = slam::openSequence(gtPath);
        if (!seq) return fail(seq.error());
        if (!(*seq)->groundTruth())
            return fail(kpn::Error(gtPath + ": the sequence has no ground truth"));
        groundTruth = *(*seq)->groundTruth();
        for (size_t i = 0; i < (*seq)->size(); ++i) frames.push_back((*seq)->timestamp(i));
    } else {
        auto gt = slam::readReferenceTrajectory(gtPath);
        if (!gt) return fail(gt.error());
        groundTruth = std::move(*gt);
    }
    if (!cam.empty()) {
        auto sensor = slam::readAslCameraSensor(cam);
        if (!sensor) return fail(sensor.error());
        options.sensorOffset = sensor->T_BS.translation();
    }

    auto r = slam::computeAte(*estimate, groundTruth, options, frames);
    if (!r) return fail(r.error());
    std::printf("matched %zu/%zu poses  span %.1fs  (GT path length over matched %.2f m)\n",
                r->matched, r->estimated, r->span, r->pathLength);
    std::printf("alignment: %s  scale %.6f\n", options.withScale ? "Sim3" : "SE3",
                r->alignment.scale());
    std::printf("ATE RMSE %.4f m  mean %.4f  median %.4f  max %.4f\n", r->rmse, r->mean, r->median,
                r->max);
    std::printf("coverage %.1f%% (%zu of %zu ground-truth frames)\n", 100.0 * r->coverage,
                r->coveredFrames, r->referenceFrames);

    if (!save.empty()) {
        std::FILE* f = std::fopen(save.c_str(), "w");
        if (!f) return fail(kpn::Error(save + ": cannot open for writing"));
        for (size_t i = 0; i < r->matched; ++i)
            std::fprintf(f, "%.6f %.6f %.6f %.6f\n", r->times[i], r->aligned[i].x(),
                         r->aligned[i].y(), r->aligned[i].z());
        if (std::fclose(f) != 0) return fail(kpn::Error(save + ": write error"));
    }
    if (!plot.empty()) {
        // Ground truth over the span the estimate covers.
        const auto [t0, t1] = std::minmax_element(r->times.begin(), r->times.end());
        std::vector<Eigen::Vector3d> gtPositions;
        for (const auto& p : groundTruth)
            if (p.timestamp >= *t0 && p.timestamp <= *t1)
                gtPositions.push_back(p.Twc.translation());
        slam::TrajectoryPlotOptions po;
        char title[128];
        std::snprintf(title, sizeof title, "ATE RMSE %.3f m (%s), %zu poses", r->rmse,
                      options.withScale ? "Sim3" : "SE3", r->matched);
        po.title = title;
        if (auto st = slam::writeTrajectoryPlot(plot, gtPositions, r->aligned, po); !st)
            return fail(st.error());
    }
    return 0;
}
