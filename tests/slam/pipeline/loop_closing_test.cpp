// Place recognition end to end on the synthetic scenes (exact ground truth):
// a loop flown around the room is detected and closed, blanked frames are
// recovered by relocalisation, and a saved map is tracked in again, with
// mapping or localisation only.
// Measured on room_loop: the loop closes at frame 445 (keyframe 138 with 0);
// its global adjustment, 59 727 observations, is merged at frame 595
// (SlamConfig::globalBaObservationsPerSecond); ATE 0.0055 m, against 0.0080
// m for the frames before the loop before it closed and 0.0134 m without loop
// closing.
#include <gtest/gtest.h>

#include <filesystem>

#include "kpn/topology.h"
#include "run_helpers.h"
#include "slam/pipeline/slam_network.h"

namespace slam {
namespace {

double ateOf(const Trajectory& t, const Sequence& seq) {
    auto ate = computeAte(t, *seq.groundTruth(), AteOptions{});
    EXPECT_TRUE(ate.ok()) << ate.error().message;
    return ate ? ate->rmse : -1.0;
}

// The poses of `t` at the timestamps of `subset`.
Trajectory restrictTo(const Trajectory& t, const Trajectory& subset) {
    Trajectory out;
    size_t j = 0;
    for (const auto& p : subset) {
        while (j < t.size() && t[j].timestamp < p.timestamp) ++j;
        if (j < t.size() && t[j].timestamp == p.timestamp) out.push_back(t[j]);
    }
    return out;
}

// Two trajectories of the same frames, in the same coordinates: the largest
// distance between their camera centres, and the span of b's path (its
// centres' largest distance from its first).
std::pair<double, double> largestDifference(const Trajectory& a, const Trajectory& b) {
    double worst = 0, span = 0;
    for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
        worst = std::max(worst, (a[k].Twc.translation() - b[k].Twc.translation()).norm());
        span = std::max(span, (b[k].Twc.translation() - b.front().Twc.translation()).norm());
    }
    return {worst, span};
}

struct Camera {
    std::optional<PinholeCamera> cam;
    SlamConfig config;
    explicit Camera(const Sequence& seq) {
        cam = *PinholeCamera::create(seq.camera());
        setCameraRate(config.tracking, seq.camera().fps);
    }
};

TEST(LoopClosingEndToEnd, RoomLoopIsClosedAndTheDriftRemoved) {
    auto seq = openSequence("synthetic:room_loop");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    SlamSystem sys(*c.cam, c.config, test::shippedVocabulary());
    Trajectory beforeLoop;
    std::vector<LoopReport> loops;
    int globalMerges = 0;
    uint64_t mergeDue = 0;
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        ASSERT_TRUE(img.ok());
        // What the trajectory was just before the first correction.
        if (loops.empty()) beforeLoop = sys.trajectory();
        auto out = sys.processFrame(i, (*seq)->timestamp(i), sys.features(*img));
        for (const auto& job : out.baJobs) {
            if (!job->global) continue;
            // Due later the more the map holds (SlamConfig::globalBaObservationsPerSecond).
            mergeDue = i + globalBaLagFrames(job->observations.size(), c.cam->intrinsics().fps,
                                             c.config.globalBaLagFrames, c.config.globalBaObservationsPerSecond);
            EXPECT_EQ(job->applyAtFrame, mergeDue);
            EXPECT_GT(job->applyAtFrame, i + static_cast<uint64_t>(c.config.globalBaLagFrames))
                << job->observations.size() << " observations";
            std::printf("frame %zu: global adjustment of %zu observations, due at frame %llu\n", i,
                        job->observations.size(), static_cast<unsigned long long>(mergeDue));
        }
        if (out.globalBa) {
            ++globalMerges;
            EXPECT_EQ(i, mergeDue);
            std::printf("frame %zu: global adjustment merged: %d keyframes and %d points adjusted, %d keyframes and "
                        "%d points created meanwhile moved with it, %d observations erased as outliers\n",
                        i, out.globalBa->adjustedKeyFrames, out.globalBa->adjustedPoints,
                        out.globalBa->propagatedKeyFrames, out.globalBa->propagatedPoints, out.globalBa->outliers);
            EXPECT_GT(out.globalBa->adjustedKeyFrames, 50);
        }
        for (const auto& l : out.loops) {
            std::printf("frame %zu: loop keyframe %llu -> %llu, %d matches, scale %.3f, %d keyframes moved, "
                        "graph %d keyframes / %d edges\n",
                        i, static_cast<unsigned long long>(l.currentKeyFrame),
                        static_cast<unsigned long long>(l.loopKeyFrame), l.matches, l.scale, l.correctedKeyFrames,
                        l.graphKeyFrames, l.graphEdges);
            loops.push_back(l);
        }
    }
    ASSERT_TRUE(sys.finish().ok());
    ASSERT_FALSE(loops.empty()) << "no loop closed on room_loop";
    // Merged in the run, or by finish() when due after the last frame (the
    // loop 150 frames before the end, as room_loop's nearly is).
    EXPECT_EQ(sys.globalAdjustments(), static_cast<int>(loops.size()))
        << "each loop is followed by a global adjustment";
    EXPECT_EQ(globalMerges + (mergeDue >= (*seq)->size() ? 1 : 0), sys.globalAdjustments());
    EXPECT_GT(loops.front().currentKeyFrame, loops.front().loopKeyFrame + 100) << "a loop must join distant keyframes";
    const Trajectory after = sys.trajectory();
    const double ateBefore = ateOf(beforeLoop, **seq);
    const double ateAfterSameFrames = ateOf(restrictTo(after, beforeLoop), **seq);
    const double ateWhole = ateOf(after, **seq);
    std::printf("room_loop: %zu poses before the loop, ATE %.4f m before closing, %.4f m after (same frames); "
                "whole run %zu poses, ATE %.4f m\n",
                beforeLoop.size(), ateBefore, ateAfterSameFrames, after.size(), ateWhole);
    EXPECT_LT(ateAfterSameFrames, ateBefore);

    // The same sequence without a vocabulary: no loop, the drift stays.
    SlamSystem noLoop(*c.cam, c.config);
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        noLoop.processFrame(i, (*seq)->timestamp(i), noLoop.features(*img));
    }
    ASSERT_TRUE(noLoop.finish().ok());
    const double ateWithout = ateOf(noLoop.trajectory(), **seq);
    std::printf("room_loop whole run: ATE %.4f m with loop closing, %.4f m without (%zu poses)\n", ateWhole,
                ateWithout, noLoop.trajectory().size());
    EXPECT_LT(ateWhole, 0.6 * ateWithout);
    EXPECT_LT(ateWhole, 0.010);
    EXPECT_GE(static_cast<double>(after.size()), 0.95 * static_cast<double>((*seq)->size()));

    // The same run as the paper's map3 network (replicated tracking and
    // mapping, local adjustments solved by LM replicas, the global one by
    // LC's worker, the ones the loop made stale dropped), with every channel
    // at capacity 1 to make hand-offs as tight as they get: bit for bit the
    // sequential result. (The shipped capacities are covered without loops
    // by network_test.cpp and by slam-bench.)
    auto topo = loadSlamTopology(std::string(KPNSLAM_SOURCE_DIR) + "/config/kpn/map3.yaml");
    ASSERT_TRUE(topo.ok()) << topo.error().message;
    topo->policy = kpn::CorePolicy::Fold;
    for (auto& ch : topo->channels) ch.options.capacity = 1;
    for (auto& p : topo->processes) p.fan.capacity = 1;
    SlamSystem netSys(*c.cam, c.config, test::shippedVocabulary());
    SlamNetwork net(netSys, *topo);
    auto src = makeSequenceSource(**seq, false);
    ASSERT_TRUE(net.run(*src).ok());
    EXPECT_EQ(netSys.loopsClosed(), static_cast<int>(loops.size()));
    EXPECT_EQ(netSys.globalAdjustments(), sys.globalAdjustments());
    const Trajectory netTraj = netSys.trajectory();
    ASSERT_EQ(netTraj.size(), after.size());
    for (size_t i = 0; i < after.size(); ++i) {
        ASSERT_EQ(netTraj[i].timestamp, after[i].timestamp);
        ASSERT_EQ(netTraj[i].Twc.matrix(), after[i].Twc.matrix()) << "pose " << i;
    }
}

TEST(LoopClosingEndToEnd, BlankedFramesAreRecoveredByRelocalisation) {
    auto seq = openSequence("synthetic:room_short?blank=110-121");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    SlamSystem sys(*c.cam, c.config, test::shippedVocabulary());
    std::vector<TrackingState> state;
    int resets = 0;
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        ASSERT_TRUE(img.ok());
        auto out = sys.processFrame(i, (*seq)->timestamp(i), sys.features(*img));
        state.push_back(out.state);
        resets += out.mapReset;
        if (i > 0 && out.state != state[i - 1])
            std::printf("frame %zu: %s, %d inliers\n", i, toString(out.state), out.inliers);
    }
    ASSERT_TRUE(sys.finish().ok());
    EXPECT_EQ(resets, 0) << "the map must survive the blank";
    EXPECT_EQ(state[109], TrackingState::Ok);
    EXPECT_EQ(state[115], TrackingState::Lost);
    size_t relocalisedAt = 0;
    for (size_t i = 122; i < state.size() && !relocalisedAt; ++i)
        if (state[i] == TrackingState::Ok) relocalisedAt = i;
    ASSERT_GT(relocalisedAt, 0u) << "never relocalised after the blank";
    EXPECT_LE(relocalisedAt, 124u);
    size_t lostAfter = 0;
    for (size_t i = relocalisedAt; i < state.size(); ++i) lostAfter += state[i] != TrackingState::Ok;
    EXPECT_EQ(lostAfter, 0u) << "frames lost after relocalising";
    const double ate = ateOf(sys.trajectory(), **seq);
    std::printf("blank 110-121: relocalised at frame %zu, ATE %.4f m over %zu poses\n", relocalisedAt, ate,
                sys.trajectory().size());
    EXPECT_LT(ate, 0.015);

    // Losing and relocalising inside a network of two tracking replicas and
    // one mapping process, capacity 1 everywhere: the sequential result, bit
    // for bit.
    auto topo = kpn::parseTopology("policy: fold\n"
                                   "defaults: {capacity: 1, wait: blocking}\n"
                                   "processes:\n"
                                   "  - {name: LI, type: load_images, cores: [4]}\n"
                                   "  - {name: T, type: tracking, replicas: 2}\n"
                                   "  - {name: LM, type: local_mapping, replicas: 1}\n"
                                   "  - {name: LC, type: loop_closing, cores: [7]}\n"
                                   "channels:\n"
                                   "  - {from: LI.out, to: T.in}\n"
                                   "  - {from: T.out, to: LM.in}\n"
                                   "  - {from: LM.out, to: LC.in}\n",
                                   "t2-lm1-capacity1");
    ASSERT_TRUE(topo.ok()) << topo.error().message;
    SlamSystem netSys(*c.cam, c.config, test::shippedVocabulary());
    SlamNetwork net(netSys, *topo);
    auto src = makeSequenceSource(**seq, false);
    ASSERT_TRUE(net.run(*src).ok());
    const Trajectory a = sys.trajectory(), b = netSys.trajectory();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].Twc.matrix(), b[i].Twc.matrix()) << "pose " << i;
}

TEST(LoopClosingEndToEnd, SavedMapIsTrackedInAgainAfterARestart) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    const auto dir = std::filesystem::temp_directory_path() / ("kpnslam_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "room.map").string();
    constexpr size_t kSplit = 100;

    SlamSystem first(*c.cam, c.config, test::shippedVocabulary());
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        if (i == kSplit) {
            ASSERT_TRUE(first.saveMap(path).ok());
        }
        auto img = (*seq)->image(i);
        first.processFrame(i, (*seq)->timestamp(i), first.features(*img));
    }
    ASSERT_TRUE(first.finish().ok());

    SlamSystem second(*c.cam, c.config, test::shippedVocabulary());
    auto loaded = second.loadMap(path);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_GT(second.map().numKeyFrames(), 10u);
    std::vector<TrackingState> state;
    for (size_t i = kSplit; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        state.push_back(second.processFrame(i, (*seq)->timestamp(i), second.features(*img)).state);
    }
    ASSERT_TRUE(second.finish().ok());
    std::filesystem::remove_all(dir);
    EXPECT_EQ(state.front(), TrackingState::Ok) << "the first frame after the restart relocalises in the loaded map";
    for (size_t k = 0; k < state.size(); ++k) EXPECT_EQ(state[k], TrackingState::Ok) << "frame " << kSplit + k;

    // Same map, same frames: the continued run and the uninterrupted one
    // agree, in the map's own coordinates (no alignment).
    const Trajectory a = restrictTo(first.trajectory(), second.trajectory());
    const Trajectory b = second.trajectory();
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(b.size(), 90u);
    const auto [worst, span] = largestDifference(a, b);
    std::printf("restart at frame %zu: %zu poses, largest difference to the uninterrupted run %.4f (path span %.3f, "
                "map units), ATE %.4f m\n",
                kSplit, b.size(), worst, span, ateOf(b, **seq));
    EXPECT_LT(worst, 0.02 * span);
    EXPECT_LT(ateOf(b, **seq), 0.015);
}

TEST(LoopClosingEndToEnd, LocalisationOnlyTracksInASavedMapAndLeavesItAsItWas) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    const auto dir = std::filesystem::temp_directory_path() / ("kpnslam_loc_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "room.map").string();

    SlamSystem first(*c.cam, c.config, test::shippedVocabulary());
    EXPECT_FALSE(first.setLocalisationOnly(true).ok()) << "nothing to localise in before a map exists";
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        first.processFrame(i, (*seq)->timestamp(i), first.features(*img));
    }
    ASSERT_TRUE(first.finish().ok());
    ASSERT_TRUE(first.saveMap(path).ok());

    SlamSystem second(*c.cam, c.config, test::shippedVocabulary());
    ASSERT_TRUE(second.loadMap(path).ok());
    ASSERT_TRUE(second.setLocalisationOnly(true).ok());
    EXPECT_TRUE(second.localisationOnly());
    const size_t keyFrames = second.map().numKeyFrames(), points = second.map().numMapPoints();
    const Trajectory kfBefore = second.keyFrameTrajectory();
    size_t tracked = 0;
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        const FrameOutcome out = second.processFrame(i, (*seq)->timestamp(i), second.features(*img));
        EXPECT_EQ(out.newKeyFrames, 0) << "frame " << i;
        EXPECT_TRUE(out.baJobs.empty()) << "frame " << i;
        tracked += out.state == TrackingState::Ok;
    }
    ASSERT_TRUE(second.finish().ok());
    std::filesystem::remove_all(dir);
    EXPECT_EQ(second.map().numKeyFrames(), keyFrames);
    EXPECT_EQ(second.map().numMapPoints(), points);
    const Trajectory kfAfter = second.keyFrameTrajectory();
    ASSERT_EQ(kfAfter.size(), kfBefore.size());
    for (size_t k = 0; k < kfAfter.size(); ++k)
        ASSERT_EQ(kfAfter[k].Twc.matrix(), kfBefore[k].Twc.matrix()) << "keyframe " << k << " moved";

    // Localised, not re-mapped: the poses are the mapping run's, in its
    // coordinates (no alignment). The frames before the first run's
    // initial pair have poses here only.
    const Trajectory a = restrictTo(first.trajectory(), second.trajectory());
    const Trajectory b = restrictTo(second.trajectory(), a);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(b.size(), 190u);
    const auto [worst, span] = largestDifference(a, b);
    std::printf("localisation only: %zu of %zu frames tracked in a map of %zu keyframes, largest difference to the "
                "mapping run %.4f (path span %.3f), ATE %.4f m\n",
                tracked, (*seq)->size(), keyFrames, worst, span, ateOf(second.trajectory(), **seq));
    EXPECT_GE(tracked, (*seq)->size() * 95 / 100);
    EXPECT_LT(worst, 0.02 * span);
    EXPECT_LT(ateOf(second.trajectory(), **seq), 0.015);
}

TEST(LoopClosingEndToEnd, LocalisationOnlySwitchedOnMidRunStopsTheMapGrowingUntilSwitchedOff) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    SlamSystem sys(*c.cam, c.config, test::shippedVocabulary());
    // A short window: the camera flies on into ground the map does not
    // cover yet, where tracking without mapping would soon be lost.
    const size_t n = (*seq)->size(), on = n / 3, off = on + 10;
    size_t keyFramesAtOn = 0, newBefore = 0, newWhileOn = 0, newAfter = 0;
    for (size_t i = 0; i < n; ++i) {
        if (i == on) {
            ASSERT_TRUE(sys.setLocalisationOnly(true).ok());
            keyFramesAtOn = sys.map().numKeyFrames();
        }
        if (i == off) {
            EXPECT_EQ(sys.map().numKeyFrames(), keyFramesAtOn);
            ASSERT_TRUE(sys.setLocalisationOnly(false).ok());
        }
        auto img = (*seq)->image(i);
        const FrameOutcome out = sys.processFrame(i, (*seq)->timestamp(i), sys.features(*img));
        (i < on ? newBefore : i < off ? newWhileOn : newAfter) += static_cast<size_t>(out.newKeyFrames);
    }
    ASSERT_TRUE(sys.finish().ok());
    EXPECT_GT(keyFramesAtOn, 5u);
    EXPECT_EQ(newWhileOn, 0u);
    std::printf("keyframes: %zu before localisation only, %zu during, %zu after it\n", newBefore, newWhileOn, newAfter);
    EXPECT_GT(newAfter, 0u) << "mapping resumes once switched off";
    EXPECT_LT(ateOf(sys.trajectory(), **seq), 0.015);
}

// SlamConfig::maxKeyFrames: the map never holds more keyframes than its
// bound; a frame that finds it full creates none (and says so), and tracking
// goes on in the map it has.
TEST(LoopClosingEndToEnd, ABoundedMapStopsGrowingAtItsBound) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    Camera c(**seq);
    c.config.maxKeyFrames = 20;
    SlamSystem sys(*c.cam, c.config, test::shippedVocabulary());
    size_t largest = 0, fullFrames = 0, trackedWhileFull = 0, keyFramesBefore = 0;
    for (size_t i = 0; i < (*seq)->size(); ++i) {
        auto img = (*seq)->image(i);
        const FrameOutcome out = sys.processFrame(i, (*seq)->timestamp(i), sys.features(*img));
        largest = std::max(largest, out.mapKeyFrames);
        if (out.mapFull) {
            EXPECT_GE(keyFramesBefore, 20u) << "frame " << i << " called the map full";
            EXPECT_EQ(out.newKeyFrames, 0) << "frame " << i;
            ++fullFrames;
            trackedWhileFull += out.state == TrackingState::Ok;
        } else {
            EXPECT_LT(keyFramesBefore, 20u) << "frame " << i << " found the map full without saying so";
        }
        keyFramesBefore = out.mapKeyFrames;
    }
    ASSERT_TRUE(sys.finish().ok());
    std::printf("bound of 20 keyframes: largest map %zu, %zu frames found it full, %zu of them tracked\n", largest,
                fullFrames, trackedWhileFull);
    EXPECT_EQ(largest, 20u);
    EXPECT_GT(fullFrames, 0u);
    EXPECT_GT(trackedWhileFull, 0u);
}

}  // namespace
}  // namespace slam
