// KpnSlamBackend (backend = kpn) without the daemon around it: frames of a
// synthetic sequence submitted from a capture thread, as FramePump does.
// - a mapping on cores this machine lacks is refused by start() (it used to
//   start a backend with no pipeline behind it: frames accepted, never
//   processed, the error only in the tracking state);
// - reconfigure() (a profile with another replication count) while the
//   capture thread keeps submitting loses no frame and keeps tracking (the
//   inbox used to be replaced under the capture thread's feet), and a bad
//   mapping is refused before the running network is stopped.
#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "daemon_factory.h"
#include "slam/io/ate.h"
#include "slam/io/sequence.h"
#include "slam/io/tum_trajectory.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using test::TempDir;

int firstAllowedCpu() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) return c;
    return 0;
}

// A SLAM topology with `replicas` tracking and local-mapping replicas.
std::string writeTopology(const TempDir& t, const std::string& name, int replicas) {
    const std::string r = std::to_string(replicas);
    return t.write(name + ".yaml", "policy: strict\ndefaults: {capacity: 8, wait: blocking}\nprocesses:\n"
                                   "  - {name: LI, type: load_images}\n"
                                   "  - {name: T, type: tracking, replicas: " + r + "}\n"
                                   "  - {name: LM, type: local_mapping, replicas: " + r + "}\n"
                                   "  - {name: LC, type: loop_closing}\n"
                                   "channels:\n  - {from: LI.out, to: T.in, capacity: 4}\n"
                                   "  - {from: T.out, to: LM.in}\n  - {from: LM.out, to: LC.in}\n");
}

// Every process (every replica) on `cpu`.
Mapping mappingOn(const std::string& name, const std::string& file, int replicas, int cpu) {
    Mapping m;
    m.name = name;
    m.source = file;
    m.pins.push_back({"LI", 0, {cpu}});
    for (int r = 0; r < replicas; ++r) {
        m.pins.push_back({"T", r, {cpu}});
        m.pins.push_back({"LM", r, {cpu}});
    }
    m.pins.push_back({"LC", 0, {cpu}});
    return m;
}

std::unique_ptr<SlamBackend> kpnBackend(const std::string& sequence) {
    DaemonConfig c;
    c.daemon.backend = "kpn";
    c.source = "replay";
    c.replayPath = sequence;
    auto b = makeBackend(c);
    EXPECT_TRUE(b) << b.error().message;
    return b ? std::move(*b) : nullptr;
}

template <typename Pred>
bool waitUntil(double timeoutS, Pred done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutS);
    while (!done()) {
        if (std::chrono::steady_clock::now() > until) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

// The shipped defaults run SLAM (they used to run the passthrough backend,
// which only counts frames); a live camera has no calibration of its own, so
// without daemon.calibration slamd refuses to start and says what to set.
TEST(DaemonFactory, DefaultsRunSlamAndALiveCameraNeedsACalibration) {
    DaemonConfig c;
    EXPECT_EQ(c.daemon.backend, "kpn");
    ASSERT_EQ(c.source, "v4l2");
    auto none = makeBackend(c);
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().message.find("daemon.calibration is empty"), std::string::npos) << none.error().message;
    EXPECT_NE(none.error().message.find("source = v4l2"), std::string::npos) << none.error().message;
    EXPECT_NE(none.error().message.find("daemon.backend = null"), std::string::npos) << none.error().message;

    c.daemon.calibration = "/nonexistent/camera.yaml";
    auto missing = makeBackend(c);
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("/nonexistent/camera.yaml"), std::string::npos) << missing.error().message;

    c.daemon.calibration = KPNSLAM_CONFIG_DIR "/camera/euroc.yaml";
    c.daemon.vocabulary = "none";
    auto ok = makeBackend(c);
    ASSERT_TRUE(ok) << ok.error().message;
    EXPECT_EQ((*ok)->name(), "kpn-slam");
}

TEST(DaemonFactory, CalibrationRateAndRefRatioReachTheSlamSettings) {
    DaemonConfig c;
    c.daemon.calibration = KPNSLAM_CONFIG_DIR "/camera/euroc.yaml";
    auto d = slamSetup(c);
    ASSERT_TRUE(d) << d.error().message;
    EXPECT_FLOAT_EQ(d->slam.tracking.refRatio, 0.9f);  // ORB-SLAM2's, the default
    EXPECT_EQ(d->slam.orb.nFeatures, 1000);            // ORBextractor.nFeatures of the file
    EXPECT_DOUBLE_EQ(d->intrinsics.fx, 458.654);       // Camera.fx
    c.daemon.refRatio = 0.75;
    auto r = slamSetup(c);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_FLOAT_EQ(r->slam.tracking.refRatio, 0.75f);
    EXPECT_EQ(r->slam.tracking.maxFramesBetweenKeyFrames, 20);  // a second at Camera.fps 20
    EXPECT_EQ(r->slam.maxKeyFrames, 4000u);  // daemon.max_keyframes's default
    c.daemon.maxKeyFrames = 0;
    EXPECT_EQ(slamSetup(c)->slam.maxKeyFrames, 0u);
}

// The kpn backend on the short synthetic replay, without a vocabulary, its
// state under t/state.
DaemonConfig replayInto(const TempDir& t) {
    DaemonConfig c;
    c.source = "replay";
    c.replayPath = "synthetic:room_short";
    c.daemon.vocabulary = "none";
    c.daemon.stateDir = t / "state";
    return c;
}

// daemon.load_map: an absent file is refused unless load_map_missing = empty,
// a relative path lies under state_dir, and a file that is not a map is
// refused by makeBackend() (so slamd stops at its requirement checks, before
// its stop could overwrite the file) with the file and the reason named.
TEST(DaemonFactory, LoadMapIsResolvedUnderTheStateDirAndRefusedWhenAbsentOrNotAMap) {
    TempDir t;
    DaemonConfig c = replayInto(t);
    c.daemon.loadMap = "maps/flight.kmap";
    const std::string full = t / "state/maps/flight.kmap";

    auto absent = makeBackend(c);
    ASSERT_FALSE(absent);
    EXPECT_NE(absent.error().message.find("daemon.load_map: " + full + " does not exist"), std::string::npos)
        << absent.error().message;
    EXPECT_NE(absent.error().message.find("load_map_missing = empty"), std::string::npos) << absent.error().message;

    c.daemon.loadMapMissing = "empty";
    auto fresh = mapToLoad(c);
    ASSERT_TRUE(fresh) << fresh.error().message;
    EXPECT_EQ(*fresh, "");
    auto empty = makeBackend(c);
    ASSERT_TRUE(empty) << empty.error().message;
    EXPECT_EQ((*empty)->stats().mapLoadedFrom, "");

    // Present but not a map: refused whatever load_map_missing says.
    t.write("state/maps/flight.kmap", "not a map at all\n");
    auto resolved = mapToLoad(c);
    ASSERT_TRUE(resolved) << resolved.error().message;
    EXPECT_EQ(*resolved, full);
    auto garbage = makeBackend(c);
    ASSERT_FALSE(garbage);
    EXPECT_NE(garbage.error().message.find("daemon.load_map: " + full + ": not a kpnslam map file"), std::string::npos)
        << garbage.error().message;

    c.daemon.loadMap = t / "state/maps";  // absolute, and a directory
    auto dir = makeBackend(c);
    ASSERT_FALSE(dir);
    EXPECT_NE(dir.error().message.find(t / "state/maps is not a regular file"), std::string::npos)
        << dir.error().message;
}

// daemon.map_mode = localise needs a map to localise in: without load_map,
// or with load_map_missing = empty and no file yet, slamd refuses to start.
TEST(DaemonFactory, LocaliseModeWithoutAMapToLoadIsRefused) {
    TempDir t;
    DaemonConfig c = replayInto(t);
    c.daemon.mapMode = "localise";
    auto none = makeBackend(c);
    ASSERT_FALSE(none);
    EXPECT_EQ(none.error().message,
              "daemon.map_mode = localise needs a map to localise in, and daemon.load_map is empty: set "
              "daemon.load_map to a map an earlier run saved, or map_mode = build");
    c.daemon.loadMap = "map.kmap";
    c.daemon.loadMapMissing = "empty";
    auto absent = makeBackend(c);
    ASSERT_FALSE(absent);
    EXPECT_NE(absent.error().message.find("daemon.load_map (map.kmap) does not exist yet"), std::string::npos)
        << absent.error().message;
    c.daemon.mapMode = "build";
    auto building = makeBackend(c);
    ASSERT_TRUE(building) << building.error().message;
    EXPECT_EQ((*building)->stats().localisationOnly, std::optional<bool>(false));
    EXPECT_FALSE((*building)->setLocalisationOnly(true)) << "an empty map has nothing to localise in";
}

TEST(KpnSlamBackend, StartRefusesAMappingOnCoresThisMachineDoesNotHave) {
    TempDir t;
    const std::string file = writeTopology(t, "one", 1);
    auto backend = kpnBackend("synthetic:room_short?frames=5");
    ASSERT_TRUE(backend);
    Mapping bad = mappingOn("bad", file, 1, firstAllowedCpu());
    bad.pins.front().cpus = {1000};  // LI
    const kpn::Status st = backend->start(bad);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("core 1000"), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find("mapping 'bad'"), std::string::npos) << st.error().message;
    Frame f;
    f.gray = cv::Mat(480, 752, CV_8UC1, cv::Scalar(0));
    EXPECT_FALSE(backend->trySubmit(f));  // nothing runs: nothing accepted
    EXPECT_TRUE(backend->drainAndStop());
}

TEST(KpnSlamBackend, ReconfigureWhileFramesArriveLosesNoFrameAndKeepsTracking) {
    constexpr int kFrames = 70;
    const std::string spec = "synthetic:room_short?frames=" + std::to_string(kFrames);
    auto seq = slam::openSequence(spec);
    ASSERT_TRUE(seq) << seq.error().message;
    std::vector<Frame> frames;
    for (int i = 0; i < kFrames; ++i) {
        auto img = (*seq)->image(static_cast<size_t>(i));
        ASSERT_TRUE(img) << img.error().message;
        frames.push_back({(*seq)->timestamp(static_cast<size_t>(i)), static_cast<uint64_t>(i), *img});
    }
    TempDir t;
    const int cpu = firstAllowedCpu();
    const Mapping one = mappingOn("one", writeTopology(t, "one", 1), 1, cpu);
    const Mapping two = mappingOn("two", writeTopology(t, "two", 2), 2, cpu);
    Mapping bad = two;
    bad.name = "bad";
    bad.pins.back().cpus = {1000};

    auto backend = kpnBackend(spec);
    ASSERT_TRUE(backend);
    ASSERT_TRUE(backend->start(one));
    std::atomic<int> submitted{0};
    std::atomic<bool> stop{false};
    std::thread capture([&] {  // FramePump for a replay at full speed: retry a refused frame
        for (const Frame& f : frames) {
            while (!stop && !backend->trySubmit(f)) std::this_thread::sleep_for(std::chrono::microseconds(200));
            if (stop) return;
            ++submitted;
        }
    });
    EXPECT_TRUE(waitUntil(60, [&] { return backend->stats().framesProcessed >= 30; }));
    EXPECT_TRUE(backend->reconfigure(two));  // drains "one", continues on "two", same map
    EXPECT_EQ(backend->stats().mapping, "two");
    const uint64_t atSwitch = backend->stats().framesProcessed;
    const kpn::Status refused = backend->reconfigure(bad);
    EXPECT_FALSE(refused);
    if (!refused) {
        EXPECT_NE(refused.error().message.find("core 1000"), std::string::npos) << refused.error().message;
    }
    // "two" still runs (it used to be stopped for a network that never started).
    EXPECT_EQ(backend->stats().trackingState.rfind("failed", 0), std::string::npos) << backend->stats().trackingState;
    EXPECT_EQ(backend->stats().mapping, "two");
    EXPECT_TRUE(backend->setAffinity(two));
    EXPECT_TRUE(waitUntil(60, [&] { return backend->stats().framesProcessed > atSwitch + 5; }));
    EXPECT_EQ(backend->stats().mapping, "two");
    // Mid-stream, the replicated network tracks on the map built by the first one.
    EXPECT_EQ(backend->stats().trackingState, "tracking");

    const bool allIn = waitUntil(90, [&] { return submitted == kFrames; });
    stop = true;
    capture.join();
    EXPECT_TRUE(allIn);
    ASSERT_TRUE(backend->drainAndStop());
    const BackendStats s = backend->stats();
    EXPECT_EQ(s.framesSubmitted, static_cast<uint64_t>(kFrames));
    EXPECT_EQ(s.framesProcessed, static_cast<uint64_t>(kFrames));
    EXPECT_EQ(s.trackingState, "tracking");
    // The monitor's verdict on the last network, and tracking's waits for
    // the adjustments LocalMapping solves (a path back that no channel shows).
    ASSERT_TRUE(s.bottleneck);
    EXPECT_FALSE(s.bottleneck->name.empty());
    EXPECT_NE(s.bottleneck->reason.find("busy share"), std::string::npos) << s.bottleneck->reason;
    EXPECT_GT(s.bottleneck->windowS, 0.0);
    EXPECT_GT(s.bottleneck->busyShare, 0.0);
    int trackingReplicas = 0;
    for (const auto& p : s.processes) {
        if (p.name != "T#0" && p.name != "T#1") continue;
        ++trackingReplicas;
        ASSERT_EQ(p.waits.size(), 2u) << p.name;
        EXPECT_EQ(p.waits[0].what, "adjustments");
        EXPECT_EQ(p.waits[0].producer, "LM");
        EXPECT_EQ(p.waits[1].what, "global adjustments");
        EXPECT_EQ(p.waits[1].producer, "LC");
        EXPECT_LE(p.waits[0].blockedS + p.waits[1].blockedS, p.blockedS + 1e-9) << p.name;
    }
    EXPECT_EQ(trackingReplicas, 2);

    ASSERT_TRUE(backend->writeTrajectory(t / "trajectory.txt"));
    auto est = slam::readTumTrajectory(t / "trajectory.txt");
    ASSERT_TRUE(est) << est.error().message;
    EXPECT_GE(est->size(), 40u);  // initialised at frame ~21, none lost after
    auto ate = slam::computeAte(*est, *(*seq)->groundTruth(), slam::AteOptions{});
    ASSERT_TRUE(ate) << ate.error().message;
    EXPECT_LT(ate->rmse, 0.03) << ate->matched << " poses";
    std::printf("[ measured ] %zu poses, ATE RMSE %.4f m\n", ate->matched, ate->rmse);
}

// The pose a status shows carries its frame's index and capture time; once
// tracking loses the camera it is marked as no longer current, and a map
// reset moves the counter a flight controller's estimator watches.
TEST(KpnSlamBackend, PoseCarriesFrameAndTimeAndAMapResetMovesItsCounter) {
    constexpr int kFrames = 60, kBlankFrom = 30, kBlankTo = 36;  // blank frames [30, 36)
    const std::string spec = "synthetic:room_short?frames=" + std::to_string(kFrames);
    auto seq = slam::openSequence(spec);
    ASSERT_TRUE(seq) << seq.error().message;
    TempDir t;
    auto backend = kpnBackend(spec);
    ASSERT_TRUE(backend);
    ASSERT_TRUE(backend->start(mappingOn("one", writeTopology(t, "one", 1), 1, firstAllowedCpu())));
    std::vector<BackendStats> after;  // stats once frame i was processed
    for (int i = 0; i < kFrames; ++i) {
        auto img = (*seq)->image(static_cast<size_t>(i));
        ASSERT_TRUE(img) << img.error().message;
        const bool blank = i >= kBlankFrom && i < kBlankTo;
        const Frame f{(*seq)->timestamp(static_cast<size_t>(i)), static_cast<uint64_t>(i),
                      blank ? cv::Mat(img->size(), img->type(), cv::Scalar(0)) : *img};
        ASSERT_TRUE(waitUntil(30, [&] { return backend->trySubmit(f); }));
        ASSERT_TRUE(waitUntil(30, [&] { return backend->stats().framesProcessed == static_cast<uint64_t>(i + 1); }));
        after.push_back(backend->stats());
    }
    ASSERT_TRUE(backend->drainAndStop());
    const BackendStats& beforeBlank = after[kBlankFrom - 1];
    ASSERT_EQ(beforeBlank.trackingState, "tracking");
    ASSERT_TRUE(beforeBlank.pose);
    EXPECT_EQ(beforeBlank.pose->frameId, static_cast<uint64_t>(kBlankFrom - 1));
    EXPECT_EQ(beforeBlank.pose->timestamp, (*seq)->timestamp(kBlankFrom - 1));
    EXPECT_EQ(beforeBlank.pose->resetCounter, 0u);
    EXPECT_EQ(beforeBlank.lastFrameId, std::optional<uint64_t>(kBlankFrom - 1));
    // Blank frames: no pose for them; the last one stays, not current.
    const BackendStats& blank = after[kBlankFrom + 1];
    EXPECT_NE(blank.trackingState, "tracking");
    ASSERT_TRUE(blank.pose);
    EXPECT_LT(blank.pose->frameId, static_cast<uint64_t>(kBlankFrom));
    EXPECT_EQ(blank.lastFrameId, std::optional<uint64_t>(kBlankFrom + 1));
    // With so few keyframes the map is reset and started again: the counter
    // moved, and the new map's poses carry it.
    const BackendStats& last = after.back();
    ASSERT_TRUE(last.pose);
    EXPECT_GE(last.pose->resetCounter, 1u) << last.trackingState;
    EXPECT_GE(last.pose->frameId, static_cast<uint64_t>(kBlankTo));
}

// daemon.max_keyframes reaches the SLAM system: the map stops at the bound,
// stats say it is full, and the bound is reported.
TEST(KpnSlamBackend, TheMapStopsAtDaemonMaxKeyframesAndStatsSayItIsFull) {
    constexpr int kFrames = 80;
    const std::string spec = "synthetic:room_short?frames=" + std::to_string(kFrames);
    auto seq = slam::openSequence(spec);
    ASSERT_TRUE(seq) << seq.error().message;
    TempDir t;
    DaemonConfig c = replayInto(t);
    c.replayPath = spec;
    c.daemon.maxKeyFrames = 10;
    auto made = makeBackend(c);
    ASSERT_TRUE(made) << made.error().message;
    auto& backend = *made;
    ASSERT_TRUE(backend->start(mappingOn("one", writeTopology(t, "one", 1), 1, firstAllowedCpu())));
    bool sawNotFull = false;
    for (int i = 0; i < kFrames; ++i) {
        auto img = (*seq)->image(static_cast<size_t>(i));
        ASSERT_TRUE(img) << img.error().message;
        const Frame f{(*seq)->timestamp(static_cast<size_t>(i)), static_cast<uint64_t>(i), *img};
        ASSERT_TRUE(waitUntil(30, [&] { return backend->trySubmit(f); }));
        ASSERT_TRUE(waitUntil(30, [&] { return backend->stats().framesProcessed == static_cast<uint64_t>(i + 1); }));
        const BackendStats s = backend->stats();
        EXPECT_LE(s.mapKeyFrames.value_or(0), 10u) << "frame " << i;
        sawNotFull = sawNotFull || !s.mapFull;
    }
    const BackendStats last = backend->stats();
    ASSERT_TRUE(backend->drainAndStop());
    EXPECT_TRUE(sawNotFull);
    EXPECT_TRUE(last.mapFull) << last.mapKeyFrames.value_or(0) << " keyframes after " << kFrames << " frames";
    EXPECT_EQ(last.mapMaxKeyFrames, 10u);
    EXPECT_EQ(last.mapKeyFrames.value_or(0), 10u);
}

}  // namespace
}  // namespace slamd
