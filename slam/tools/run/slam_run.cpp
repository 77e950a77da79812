// slam-run: runs monocular SLAM over one sequence (a dataset folder or the
// built-in synthetic scene), shows progress, writes the trajectories and
// prints the ATE where ground truth exists.

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "kpn/allocator.h"
#include "kpn/log.h"
#include "run_options.h"
#include "slam/io/ate.h"
#include "slam/io/orbslam_settings.h"
#include "slam/io/sequence.h"
#include "slam/io/trajectory_plot.h"
#include "slam/io/tum_trajectory.h"
#include "slam/pipeline/slam_system.h"
#include "slam/vocab/vocabulary.h"

namespace {

using Clock = std::chrono::steady_clock;

double peakRssMb() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

std::string sanitise(std::string s) {
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
    return s;
}

void drawProgress(size_t done, size_t total, double fps, const char* state, size_t kfs, size_t mps) {
    const int width = 30;
    const int filled = total ? static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total)) : 0;
    std::string bar(static_cast<size_t>(filled), '=');
    bar.resize(static_cast<size_t>(width), ' ');
    std::fprintf(stderr, "\r[%s] %zu/%zu %6.1f fps  %-12s kf %-4zu points %-6zu", bar.c_str(), done, total, fps, state,
                 kfs, mps);
    std::fflush(stderr);
}

int run(const slam::run::RunOptions& opt) {
    auto seq = slam::openSequence(opt.sequence);
    if (!seq) {
        std::fprintf(stderr, "slam-run: %s\n", seq.error().message.c_str());
        return 2;
    }
    slam::Sequence& sequence = **seq;

    slam::SlamConfig config;
    slam::CameraIntrinsics intrinsics = sequence.camera();
    if (opt.settings) {
        auto s = slam::readOrbSlamSettings(*opt.settings, intrinsics);
        if (!s) {
            std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
            return 2;
        }
        intrinsics = s->camera;
        config.orb = s->orb;
    }
    if (opt.features) config.orb.nFeatures = *opt.features;
    slam::setCameraRate(config.tracking, intrinsics.fps);
    config.tracking.seed = opt.seed;
    if (opt.keyframeGap) config.tracking.minFramesBetweenKeyFrames = *opt.keyframeGap;
    if (opt.refRatio) config.tracking.refRatio = *opt.refRatio;
    config.maxKeyFrames = static_cast<size_t>(opt.maxKeyFrames);
    if (opt.baLagFrames) config.baLagFrames = *opt.baLagFrames;
    config.mapping.bowTriangulation = opt.bowTriangulation;
    config.globalBa.enabled = opt.globalBa;
    config.mapping.baEveryKeyFrames = opt.baEveryKeyFrames;
    auto camera = slam::PinholeCamera::create(intrinsics);
    if (!camera) {
        std::fprintf(stderr, "slam-run: %s: %s\n", opt.settings.value_or(sequence.name()).c_str(),
                     camera.error().message.c_str());
        return 2;
    }

    const std::string outDir = opt.outDir.empty() ? "out/" + sanitise(sequence.name()) : opt.outDir;
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (ec) {
        std::fprintf(stderr, "slam-run: cannot create output folder %s: %s\n", outDir.c_str(), ec.message().c_str());
        return 2;
    }

    std::shared_ptr<const slam::Vocabulary> vocabulary;
    if (opt.loopClosing) {
        const std::string path = opt.vocabulary.value_or(slam::defaultVocabularyPath());
        auto v = slam::Vocabulary::load(path);
        if (!v) {
            std::fprintf(stderr, "slam-run: %s\n(--no-loop-closing runs without one)\n", v.error().message.c_str());
            return 2;
        }
        vocabulary = std::make_shared<const slam::Vocabulary>(std::move(*v));
    }
    slam::SlamSystem system(*camera, config, vocabulary);
    if (opt.loadMap) {
        if (auto s = system.loadMap(*opt.loadMap); !s) {
            std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
            return 2;
        }
        std::fprintf(stderr, "slam-run: starting in %s: %zu keyframes, %zu points\n", opt.loadMap->c_str(),
                     system.map().numKeyFrames(), system.map().numMapPoints());
        if (opt.localiseOnly) {
            if (auto s = system.setLocalisationOnly(true); !s) {
                std::fprintf(stderr, "slam-run: --localise-only: %s\n", s.error().message.c_str());
                return 2;
            }
        }
    }
    const size_t first = static_cast<size_t>(opt.firstFrame);
    if (first >= sequence.size()) {
        std::fprintf(stderr, "slam-run: --first-frame %zu: %s has %zu frames\n", first, sequence.name().c_str(),
                     sequence.size());
        return 2;
    }
    const size_t left = sequence.size() - first;
    const size_t total = opt.maxFrames >= 0 ? std::min(left, static_cast<size_t>(opt.maxFrames)) : left;
    const bool tty = opt.progress && isatty(STDERR_FILENO);
    std::vector<double> frameMs;
    std::vector<double> frameTimes;
    size_t tracked = 0, resets = 0;
    int failures = 0;
    const auto start = Clock::now();
    for (size_t i = first; i < first + total; ++i) {
        if (opt.paced) {
            const double due = sequence.timestamp(i) - sequence.timestamp(first);
            std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(due)));
        }
        auto image = sequence.image(i);
        frameTimes.push_back(sequence.timestamp(i));
        if (!image) {
            // A bad frame is skipped with its reason; the map and trajectory so far are kept.
            std::fprintf(stderr, "%sslam-run: frame %zu skipped: %s\n", tty ? "\n" : "", i,
                         image.error().message.c_str());
            ++failures;
            continue;
        }
        const auto t0 = Clock::now();
        auto features = system.features(*image);
        const auto outcome = system.processFrame(i, sequence.timestamp(i), std::move(features));
        frameMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (outcome.state == slam::TrackingState::Ok) ++tracked;
        if (outcome.mapReset) ++resets;
        for (const auto& l : outcome.loops) {
            std::fprintf(stderr, "%sslam-run: frame %zu: loop closed, keyframe %llu with %llu (%d matches, scale %.3f)\n",
                         tty ? "\n" : "", i, static_cast<unsigned long long>(l.currentKeyFrame),
                         static_cast<unsigned long long>(l.loopKeyFrame), l.matches, l.scale);
        }
        const size_t done = i + 1 - first;
        if (tty && (done % 5 == 0 || done == total)) {
            const double el = std::chrono::duration<double>(Clock::now() - start).count();
            drawProgress(done, total, el > 0 ? static_cast<double>(done) / el : 0.0, slam::toString(outcome.state),
                         system.map().numKeyFrames(), system.map().numMapPoints());
        }
    }
    if (auto s = system.finish(); !s) std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (tty) std::fprintf(stderr, "\n");

    const slam::Trajectory traj = system.trajectory();
    const slam::Trajectory kfTraj = system.keyFrameTrajectory();
    const std::string trajPath = outDir + "/trajectory.txt", kfPath = outDir + "/keyframes.txt";
    if (auto s = slam::writeTumTrajectory(trajPath, traj); !s) std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
    if (auto s = slam::writeTumTrajectory(kfPath, kfTraj); !s) std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
    bool mapSaved = false;
    if (opt.saveMap) {
        if (auto s = system.saveMap(*opt.saveMap); !s)
            std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
        else
            mapSaved = true;
    }

    std::vector<double> sorted = frameMs;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    if (first > 0 || total < sequence.size())
        std::printf("sequence      %s (frames %zu-%zu of %zu)\n", sequence.name().c_str(), first, first + total - 1,
                    sequence.size());
    else
        std::printf("sequence      %s (%zu frames)\n", sequence.name().c_str(), total);
    std::printf("mode          %s\n", opt.paced ? "paced at camera rate" : "as fast as possible");
    std::printf("frames        %zu in trajectory (%.1f%%), %zu tracked, %zu map resets, %d unreadable\n",
                traj.size(), total ? 100.0 * static_cast<double>(traj.size()) / static_cast<double>(total) : 0.0,
                tracked, resets, failures);
    std::printf("map           %zu keyframes, %zu points, %d loops closed, %d global adjustments%s%s\n",
                system.map().numKeyFrames(), system.map().numMapPoints(), system.loopsClosed(),
                system.globalAdjustments(), system.hasVocabulary() ? "" : " (loop closing off)",
                opt.maxKeyFrames ? (", bound " + std::to_string(opt.maxKeyFrames) + " keyframes").c_str() : "");
    std::printf("time          %.2f s wall, %.1f fps, per-frame median %.1f ms\n", wall,
                wall > 0 ? static_cast<double>(total) / wall : 0.0, median);
    std::printf("peak RSS      %.0f MB\n", peakRssMb());
    std::printf("trajectory    %s\n", trajPath.c_str());
    if (opt.loadMap)
        std::printf("started in    %s%s\n", opt.loadMap->c_str(), opt.localiseOnly ? " (localisation only)" : "");
    if (mapSaved) std::printf("map file      %s\n", opt.saveMap->c_str());

    const auto& gt = sequence.groundTruth();
    if (gt && traj.size() >= 3) {
        slam::AteOptions ao;
        auto ate = slam::computeAte(traj, *gt, ao, frameTimes);
        if (!ate) {
            std::printf("ATE           not computed: %s\n", ate.error().message.c_str());
        } else {
            std::printf("ATE           rmse %.4f m, mean %.4f, median %.4f, max %.4f (Sim3, %zu poses, coverage %.1f%%, scale %.3f)\n",
                        ate->rmse, ate->mean, ate->median, ate->max, ate->matched, 100.0 * ate->coverage,
                        ate->alignment.scale());
            if (opt.plot) {
                const std::string plotPath = outDir + "/trajectory.png";
                slam::TrajectoryPlotOptions po;
                po.title = sequence.name() + ": ATE " + std::to_string(ate->rmse).substr(0, 6) + " m";
                if (auto s = slam::writeTrajectoryPlot(plotPath, ate->reference, ate->aligned, po); s)
                    std::printf("plot          %s\n", plotPath.c_str());
                else
                    std::fprintf(stderr, "slam-run: %s\n", s.error().message.c_str());
            }
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    auto opt = slam::run::parseRunOptions(argc, argv);
    if (!opt) {
        std::fprintf(stderr, "slam-run: %s\n%s", opt.error().message.c_str(), slam::run::runUsage());
        return 2;
    }
    if (opt->help) {
        std::printf("%s", slam::run::runUsage());
        return 0;
    }
    kpn::log::setLevel(opt->verbose ? kpn::log::Level::Debug : kpn::log::Level::Warning);
    // Keep the large buffers of one keyframe for the next (kpn/allocator.h).
    kpn::applyAllocatorPolicyOrWarn("slam-run");
    return run(*opt);
}
