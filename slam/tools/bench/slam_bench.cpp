// slam-bench: one sequence through several execution modes back to back, in
// one process, so the figures compare on the same machine state:
//   sequential  every stage one after another on one core (the baseline)
//   map1..3     the paper's KPN mappings (config/kpn/), folded onto the
//               cores this machine has when it has fewer than 8
//   FILE        any other network configuration given with --config
// For each: frames/s, process CPU ms per frame, ms per frame by stage (the
// baseline's one thread) or busy ms per frame by process type (network
// modes: wall time outside channel waits, which includes waiting for a
// core shared with other processes), busy/blocked shares,
// channel statistics, ATE, frames tracked, and whether the trajectory and
// keyframes are identical to the baseline's. --keep-cores-awake runs every
// mode beside idle-priority spinners (idle_spinners.h), a diagnostic of
// what idle cores cost the network on this machine.

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench_options.h"
#include "idle_spinners.h"
#include "kpn/allocator.h"
#include "kpn/log.h"
#include "kpn/report.h"
#include "slam/io/ate.h"
#include "slam/io/sequence.h"
#include "slam/module/tracking.h"
#include "slam/pipeline/slam_network.h"
#include "slam/vocab/vocabulary.h"

namespace {

using Clock = std::chrono::steady_clock;

double processCpuSeconds() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The spinners of the mode being run, if any: their CPU is not the mode's.
const slambench::IdleSpinners* activeSpinners = nullptr;

double cpuSeconds() {
    return processCpuSeconds() - (activeSpinners ? activeSpinners->cpuSeconds() : 0.0);
}


// The parsed command line, and what main() derives from it for the modes.
struct Options : slambench::BenchOptions {
    std::vector<int> allowedCores;  // for the spinners
    std::shared_ptr<const slam::Vocabulary> vocabulary;
};

// Runs one mode, beside spinners when asked; the spinners stop with it.
template <typename Run>
auto withSpinners(const Options& opt, Run run) {
    std::optional<slambench::IdleSpinners> spinners;
    if (opt.keepCoresAwake) {
        spinners.emplace(opt.allowedCores);
        activeSpinners = &*spinners;
    }
    auto r = run();
    activeSpinners = nullptr;
    return r;
}

struct ModeResult {
    std::string name;
    double wall = 0, cpu = 0;
    size_t frames = 0, trajectory = 0, keyframes = 0;
    int loops = 0;
    double ate = -1, coverage = 0;
    bool identical = false, keyframesIdentical = false;
    std::string error;
    // Sequential: ms per frame by stage (one thread, so CPU time). Network
    // modes: busy ms per frame by process type, including any wait for a core.
    std::vector<std::pair<std::string, double>> stageMs;
    kpn::Report report;
    bool hasReport = false;
};

slam::Trajectory baselineTraj, baselineKfs;

// --localise-in: the mode starts in the saved map and only localises.
std::string startIn(slam::SlamSystem& sys, const Options& opt) {
    if (opt.localiseIn.empty()) return {};
    if (auto s = sys.loadMap(opt.localiseIn); !s) return s.error().message;
    if (auto s = sys.setLocalisationOnly(true); !s) return opt.localiseIn + ": " + s.error().message;
    return {};
}

bool sameTrajectory(const slam::Trajectory& a, const slam::Trajectory& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].timestamp != b[i].timestamp || a[i].Twc.matrix() != b[i].Twc.matrix()) return false;
    return true;
}

void finishResult(ModeResult& r, const slam::SlamSystem& sys, const slam::Sequence& seq, size_t frames) {
    r.frames = frames;
    const auto traj = sys.trajectory();
    const auto kfs = sys.keyFrameTrajectory();
    r.trajectory = traj.size();
    r.keyframes = kfs.size();
    r.loops = sys.loopsClosed();
    if (seq.groundTruth() && traj.size() >= 3) {
        std::vector<double> times;
        for (size_t i = 0; i < frames; ++i) times.push_back(seq.timestamp(i));
        if (auto a = slam::computeAte(traj, *seq.groundTruth(), slam::AteOptions{}, times)) {
            r.ate = a->rmse;
            r.coverage = a->coverage;
        }
    }
    if (r.name == "sequential") {
        baselineTraj = traj;
        baselineKfs = kfs;
        r.identical = r.keyframesIdentical = true;
    } else {
        r.identical = sameTrajectory(traj, baselineTraj);
        r.keyframesIdentical = sameTrajectory(kfs, baselineKfs);
    }
}

// Times the inline solves so the baseline can report mapping's share.
class TimedInlineSolver final : public slam::BaResultSource {
public:
    kpn::Result<slam::BaSolution> await(const slam::BaJob& job) override {
        const auto t0 = Clock::now();
        auto s = slam::solveBaJob(job);
        seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        return s;
    }
    double seconds = 0;
};

std::string cpuModel() {
    std::FILE* f = std::fopen("/proc/cpuinfo", "r");
    if (!f) return "unknown CPU";
    char line[512];
    std::string model = "unknown CPU";
    while (std::fgets(line, sizeof line, f)) {
        std::string l(line);
        const auto colon = l.find(':');
        if (colon == std::string::npos) continue;
        const std::string key = l.substr(0, l.find_last_not_of(" \t", colon - 1) + 1);
        if (key == "model name" || key == "Model") {
            model = l.substr(l.find_first_not_of(' ', colon + 1));
            while (!model.empty() && (model.back() == '\n' || model.back() == ' ')) model.pop_back();
            break;
        }
    }
    std::fclose(f);
    return model;
}

int cpuMhz() {
    // The core's maximum frequency from cpufreq, else what /proc/cpuinfo
    // reports (virtual machines have no cpufreq); 0 when neither says.
    std::FILE* f = std::fopen("/sys/devices/system/cpu/cpu0/cpufreq/cpuinfo_max_freq", "r");
    long khz = 0;
    if (f) {
        if (std::fscanf(f, "%ld", &khz) != 1) khz = 0;
        std::fclose(f);
    }
    if (khz > 0) return static_cast<int>(khz / 1000);
    f = std::fopen("/proc/cpuinfo", "r");
    if (!f) return 0;
    char line[512];
    double mhz = 0;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "cpu MHz : %lf", &mhz) == 1 || std::sscanf(line, "cpu MHz\t: %lf", &mhz) == 1) break;
    std::fclose(f);
    return static_cast<int>(mhz);
}

// The sequential run's per-process costs in slam-dse's service-time format
// (docs/dse.md): LI = reading frames, T = extraction + tracking, LM = local
// mapping's structural work + bundle adjustment per keyframe, LC = loop
// detection and correction per keyframe.
void writeServiceTimes(const Options& opt, const slam::Sequence& seq, const slam::SlamSystem& sys, int features,
                       double loadSec, double featSec, double baSec, size_t frames) {
    const auto st = sys.stageSeconds();
    const double n = static_cast<double>(frames);
    const double kfs = std::max<double>(1.0, static_cast<double>(st.keyFrames));
    std::FILE* f = std::fopen(opt.serviceTimes.c_str(), "w");
    if (!f) {
        std::fprintf(stderr, "slam-bench: %s: cannot open for writing\n", opt.serviceTimes.c_str());
        return;
    }
    const int mhz = cpuMhz();
    std::fprintf(f,
                 "# Per-process service times measured by slam-bench (sequential run, one core)\n"
                 "# on %s, %zu frames, %d features, %llu keyframes created.\n"
                 "# freq_mhz: the core's frequency (cpufreq maximum, else /proc/cpuinfo)%s; capacity: given with\n"
                 "# --reference-capacity (the XU4's A15 at 2.0 GHz is 1024).\n",
                 seq.name().c_str(), frames, features,
                 static_cast<unsigned long long>(st.keyFrames), mhz > 0 ? "" : " (not in sysfs here: 1 written)");
    std::fprintf(f, "version: 1\nsource: slam-bench\nreference:\n  machine: \"%s\"\n  capacity: %g\n  freq_mhz: %d\n",
                 cpuModel().c_str(), opt.referenceCapacity, mhz > 0 ? mhz : 1);
    std::fprintf(f, "keyframe_ratio: %.4f\n", std::min(1.0, static_cast<double>(st.keyFrames) / n));
    std::fprintf(f, "processes:\n");
    std::fprintf(f, "  LI: {ms_per_frame: %.3f}\n", std::max(1e-3, 1e3 * loadSec / n));
    std::fprintf(f, "  T:  {ms_per_frame: %.3f}\n", std::max(1e-3, 1e3 * (featSec + st.tracking) / n));
    std::fprintf(f, "  LM: {ms_per_keyframe: %.3f}\n", std::max(1e-3, 1e3 * (st.mapping + baSec) / kfs));
    std::fprintf(f, "  LC: {ms_per_keyframe: %.3f}\n", std::max(1e-3, 1e3 * st.loopClosing / kfs));
    std::fclose(f);
    std::printf("slam-bench: service times written to %s\n", opt.serviceTimes.c_str());
}

ModeResult runSequential(const slam::Sequence& seq, const slam::PinholeCamera& cam, const slam::SlamConfig& cfg,
                         const Options& opt) {
    ModeResult r;
    r.name = "sequential";
    // One core: the first this process may use.
    cpu_set_t old;
    CPU_ZERO(&old);
    pthread_getaffinity_np(pthread_self(), sizeof(old), &old);
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &old)) {
            cpu_set_t one;
            CPU_ZERO(&one);
            CPU_SET(c, &one);
            pthread_setaffinity_np(pthread_self(), sizeof(one), &one);
            break;
        }
    slam::SlamSystem sys(cam, cfg, opt.vocabulary);
    if (r.error = startIn(sys, opt); !r.error.empty()) {
        pthread_setaffinity_np(pthread_self(), sizeof(old), &old);
        return r;
    }
    TimedInlineSolver solver;
    auto source = slam::makeSequenceSource(seq, opt.paced, opt.maxFrames);
    double featSec = 0, seqSec = 0, loadSec = 0;
    size_t frames = 0;
    const double cpu0 = cpuSeconds();
    const auto t0 = Clock::now();
    for (;;) {
        const auto a = Clock::now();
        auto next = source->next();
        const auto b = Clock::now();
        loadSec += std::chrono::duration<double>(b - a).count();
        if (!next) break;
        if (!*next) {
            r.error = next->error().message;
            break;
        }
        auto f = sys.features((*next)->gray);
        const auto c = Clock::now();
        featSec += std::chrono::duration<double>(c - b).count();
        auto out = sys.processFrame((*next)->index, (*next)->timestamp, std::move(f), solver);
        seqSec += std::chrono::duration<double>(Clock::now() - c).count();
        if (!out) {
            r.error = out.error().message;
            break;
        }
        ++frames;
    }
    {
        const auto c = Clock::now();
        if (auto s = sys.finish(solver); !s) r.error = s.error().message;
        seqSec += std::chrono::duration<double>(Clock::now() - c).count();
    }
    r.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    r.cpu = cpuSeconds() - cpu0;
    pthread_setaffinity_np(pthread_self(), sizeof(old), &old);
    const double n = frames ? static_cast<double>(frames) : 1.0;
    r.stageMs = {{"LI", 1e3 * loadSec / n},
                 {"T-extract", 1e3 * featSec / n},
                 {"T-track+LM-structure", 1e3 * (seqSec - solver.seconds) / n},
                 {"LM-BA", 1e3 * solver.seconds / n}};
    finishResult(r, sys, seq, frames);
    if (!opt.serviceTimes.empty() && frames > 0) writeServiceTimes(opt, seq, sys, cfg.orb.nFeatures, loadSec, featSec, solver.seconds, frames);
    return r;
}

ModeResult runNetwork(const std::string& path, const slam::Sequence& seq, const slam::PinholeCamera& cam,
                      const slam::SlamConfig& cfg, const Options& opt) {
    ModeResult r;
    auto topo = slam::loadSlamTopology(path);
    r.name = std::filesystem::path(path).stem().string();
    if (!topo) {
        r.error = topo.error().message;
        return r;
    }
    if (opt.fold) topo->policy = kpn::CorePolicy::Fold;
    slam::SlamSystem sys(cam, cfg, opt.vocabulary);
    if (r.error = startIn(sys, opt); !r.error.empty()) return r;
    slam::SlamNetwork net(sys, *topo);
    auto source = slam::makeSequenceSource(seq, opt.paced, opt.maxFrames);
    size_t frames = 0;
    const double cpu0 = cpuSeconds();
    const auto t0 = Clock::now();
    kpn::Status s = net.run(*source, [&](const slam::FrameOutcome&) { ++frames; });
    r.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    r.cpu = cpuSeconds() - cpu0;
    if (!s) r.error = s.error().message;
    r.report = kpn::makeReport(net.snapshot());
    r.hasReport = true;
    const double n = frames ? static_cast<double>(frames) : 1.0;
    std::map<std::string, double> byStage;
    for (const auto& p : r.report.snapshot.processes) {
        std::string stage = p.name.substr(0, p.name.find('#'));
        byStage[stage] += 1e-6 * static_cast<double>(p.busyNs) / n;
    }
    for (const auto& [k, v] : byStage) r.stageMs.emplace_back(k, v);
    finishResult(r, sys, seq, frames);
    return r;
}

void print(const ModeResult& r, double baseFps) {
    const double fps = r.wall > 0 ? static_cast<double>(r.frames) / r.wall : 0;
    std::printf("\n== %s\n", r.name.c_str());
    if (!r.error.empty()) std::printf("   ERROR: %s\n", r.error.c_str());
    std::printf("   %zu frames in %.2f s: %.1f fps (x%.2f vs sequential), CPU %.1f ms/frame\n", r.frames, r.wall, fps,
                baseFps > 0 ? fps / baseFps : 1.0, r.frames ? 1e3 * r.cpu / static_cast<double>(r.frames) : 0.0);
    char ate[32] = "n/a";
    if (r.ate >= 0) std::snprintf(ate, sizeof ate, "%.4f m", r.ate);  // rounded as in the table
    std::printf("   tracked %zu/%zu, keyframes %zu, loops %d, ATE %s, identical to sequential: trajectory %s, keyframes %s\n",
                r.trajectory, r.frames, r.keyframes, r.loops, ate, r.identical ? "yes" : "NO",
                r.keyframesIdentical ? "yes" : "NO");
    std::printf(r.hasReport ? "   busy ms per frame by process (includes waits for a core):"
                            : "   ms per frame by stage (one thread):");
    for (const auto& [k, v] : r.stageMs) std::printf("  %s %.2f", k.c_str(), v);
    std::printf("\n");
    if (!r.hasReport) return;
    std::printf("   %-16s %8s %8s\n", "process", "busy", "blocked");
    for (const auto& p : r.report.processes)
        std::printf("   %-16s %7.1f%% %7.1f%%\n", p.name.c_str(), 100 * p.busyShare, 100 * p.blockedShare);
    std::printf("   %-34s %4s %7s %5s %9s %9s\n", "channel", "cap", "tokens", "high", "w-blocked", "r-blocked");
    for (size_t i = 0; i < r.report.channels.size(); ++i) {
        const auto& c = r.report.snapshot.channels[i];
        const auto& sh = r.report.channels[i];
        std::printf("   %-34s %4zu %7llu %5zu %8.1f%% %8.1f%%\n", c.name.c_str(), c.capacity,
                    static_cast<unsigned long long>(c.tokens), c.highWater, 100 * sh.writerBlockedShare,
                    100 * sh.readerBlockedShare);
    }
    // Waits outside the channels, per process or group (a group's replicas
    // take turns in the sequential part, so the report sums them).
    if (!r.report.unitWaits.empty()) {
        std::printf("   waits outside channels (share of the run):");
        for (const auto& w : r.report.unitWaits)
            std::printf("  %s for %s (%s) %.1f%%", w.process.c_str(), w.producer.c_str(), w.what.c_str(),
                        100 * w.blockedShare);
        std::printf("\n");
    }
    // Where replicas ran their serial work (serial_on): on the first
    // replica's cores, or their own.
    bool anySerial = false;
    for (const auto& p : r.report.snapshot.processes) {
        if (p.serialScopes == 0) continue;
        if (!anySerial) std::printf("   serial work on the first replica's cores (serial_on):");
        anySerial = true;
        std::printf("  %s %llu/%llu", p.name.c_str(), static_cast<unsigned long long>(p.serialMoved),
                    static_cast<unsigned long long>(p.serialScopes));
    }
    if (anySerial) std::printf("\n");
    // Worker threads (LC's global adjustments), outside busy/blocked.
    for (const auto& p : r.report.snapshot.processes)
        if (p.workerNs > 0)
            std::printf("   %s's worker threads (global adjustments): %.2f s\n", p.name.c_str(),
                        1e-9 * static_cast<double>(p.workerNs));
    std::printf("   bottleneck: %s (%s)\n", r.report.bottleneck.c_str(), r.report.reason.c_str());
}

int usage(const char* msg) {
    if (msg) std::fprintf(stderr, "slam-bench: %s\n", msg);
    std::fprintf(stderr, "%s", slambench::benchUsage());
    return msg ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    const char* envDir = std::getenv("KPNSLAM_CONFIG_DIR");
    auto parsed = slambench::parseBenchOptions(argc, argv, envDir ? envDir : KPNSLAM_CONFIG_DIR_DEFAULT);
    if (!parsed) return usage(parsed.error().message.c_str());
    if (parsed->help) return usage(nullptr);
    Options opt;
    static_cast<slambench::BenchOptions&>(opt) = std::move(*parsed);
    kpn::log::setLevel(kpn::log::Level::Warning);
    // Keep the large buffers of one keyframe for the next (kpn/allocator.h).
    kpn::applyAllocatorPolicyOrWarn("slam-bench");
    if (opt.loopClosing) {
        const std::string path = opt.vocabularyPath.empty() ? slam::defaultVocabularyPath() : opt.vocabularyPath;
        const auto t0 = Clock::now();
        auto v = slam::Vocabulary::load(path);
        if (!v) {
            std::fprintf(stderr, "slam-bench: %s\n", v.error().message.c_str());
            return 2;
        }
        std::printf("slam-bench: vocabulary %s loaded in %.1f ms\n", path.c_str(),
                    std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        opt.vocabulary = std::make_shared<const slam::Vocabulary>(std::move(*v));
    }
    auto seq = slam::openSequence(opt.sequence);
    if (!seq) {
        std::fprintf(stderr, "slam-bench: %s\n", seq.error().message.c_str());
        return 2;
    }
    auto cam = slam::PinholeCamera::create((*seq)->camera());
    if (!cam) {
        std::fprintf(stderr, "slam-bench: %s: %s\n", opt.sequence.c_str(), cam.error().message.c_str());
        return 2;
    }
    slam::SlamConfig cfg;
    if (opt.features) cfg.orb.nFeatures = opt.features;
    slam::setCameraRate(cfg.tracking, (*seq)->camera().fps);
    if (opt.baLagFrames) cfg.baLagFrames = *opt.baLagFrames;
    if (opt.keyframeGap) cfg.tracking.minFramesBetweenKeyFrames = *opt.keyframeGap;
    if (opt.refRatio) cfg.tracking.refRatio = *opt.refRatio;

    auto cpus = kpn::CpuInfo::current();
    std::printf("slam-bench: %s, %zu frames, %s, %d features; %zu cores allowed here%s\n", (*seq)->name().c_str(),
                opt.maxFrames ? std::min(opt.maxFrames, (*seq)->size()) : (*seq)->size(),
                opt.paced ? "paced at camera rate" : "unpaced", cfg.orb.nFeatures, cpus ? cpus->allowed.size() : 0,
                opt.fold ? " (8-core mappings folded: core c -> allowed[c mod n])" : "");
    if (!opt.localiseIn.empty())
        std::printf("slam-bench: every mode localises in %s without mapping\n", opt.localiseIn.c_str());
    if (opt.keepCoresAwake) {
        if (cpus) opt.allowedCores = cpus->allowed;
        std::printf("slam-bench: every mode beside %zu SCHED_IDLE spinners (one per allowed core); their CPU "
                    "is left out of CPU ms/frame\n",
                    opt.allowedCores.size());
    }
    std::vector<ModeResult> results;
    results.push_back(withSpinners(opt, [&] { return runSequential(**seq, *cam, cfg, opt); }));
    std::vector<std::string> configs;
    if (!opt.sequentialOnly) {
        for (const char* m : {"map1", "map2", "map3"}) configs.push_back(opt.configDir + "/kpn/" + m + ".yaml");
        for (const auto& c : opt.configs) configs.push_back(c);
    }
    for (const auto& c : configs)
        results.push_back(withSpinners(opt, [&] { return runNetwork(c, **seq, *cam, cfg, opt); }));
    const double baseFps = results[0].wall > 0 ? static_cast<double>(results[0].frames) / results[0].wall : 0;
    bool allIdentical = true;
    for (const auto& r : results) {
        print(r, baseFps);
        allIdentical = allIdentical && r.identical && r.keyframesIdentical && r.error.empty();
    }
    std::printf("\n%-12s %8s %7s %9s %8s %9s %10s\n", "mode", "fps", "ratio", "CPU ms/f", "ATE m", "tracked", "identical");
    for (const auto& r : results) {
        const double fps = r.wall > 0 ? static_cast<double>(r.frames) / r.wall : 0;
        std::printf("%-12s %8.1f %7.2f %9.1f %8.4f %5zu/%-4zu %10s\n", r.name.c_str(), fps, baseFps > 0 ? fps / baseFps : 0,
                    r.frames ? 1e3 * r.cpu / static_cast<double>(r.frames) : 0.0, r.ate, r.trajectory, r.frames,
                    r.identical && r.keyframesIdentical ? "yes" : "NO");
    }
    return allIdentical ? 0 : 1;
}
