// End to end on the shared real sequences (skipped when absent). Bounds come
// from measured runs, with a margin for other machines' floating point:
// EuRoC MH_05 segment: initialised at frame 63 from frame 57 (the drone
// barely translates before), then every frame tracked; the frames seen while
// initialising are localised against the map at frame 74, back to frame 14
// (frames 0-13, on the take-off planks, see only the far background and are
// left out as too weakly determined; TrackingParams::maxBacklogCentreDeviation):
// 571/585 = 0.976 of the frames, 106 keyframes, ATE 0.0295 m (RANSAC seeds
// 0-3: 0.0295 / 0.0325 / 0.0294 / 0.0298; ORB-SLAM2 measured here:
// 0.031-0.041 m with 88-90% of frames). The bound 0.97 leaves 3 frames of
// margin, 0.04 m a quarter over the worst seed.
// KITTI 00 first 200: initialised at frame 1, 200/200 frames, 101 keyframes,
// ATE 1.037 m (seeds 0-7: 0.96-1.18, mean 1.06; ORB-SLAM2 here: 0.75-0.90 m
// paced, 1.01-1.14 m unpaced): scale drift, most of it in the slow turn
// after frame 120. The bound 1.3 m is the worst seed and a tenth.
// Both with the shipped vocabulary; neither segment revisits a place, so no
// loop is closed and the figures equal those without one.
#include <gtest/gtest.h>

#include <filesystem>

#include "run_helpers.h"

namespace slam {
namespace {

void runDataset(const std::string& folder, int features, double maxAte, double minCoverage) {
    const std::string path = test::dataDir() + "/" + folder;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "dataset not found: " << path << " (set KPNSLAM_DATA)";
    auto seq = openSequence(path);
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    SlamConfig config;
    config.orb.nFeatures = features;
    const auto s = test::runSequence(**seq, config, 0, test::shippedVocabulary());
    std::printf("%s: %zu/%zu frames, %zu keyframes, ATE %.4f m, coverage %.3f, resets %d, loops %d\n",
                folder.c_str(), s.trajectory.size(), s.frames, s.keyframes, s.ate, s.coverage, s.resets, s.loops);
    EXPECT_GE(s.coverage, minCoverage);
    ASSERT_GE(s.ate, 0.0);
    EXPECT_LT(s.ate, maxAte);
}

TEST(DatasetTracking, EurocMH05Segment) { runDataset("euroc_MH_05_difficult_seg", 1000, 0.04, 0.97); }

TEST(DatasetTracking, Kitti00First200) { runDataset("kitti00_first200", 2000, 1.3, 0.98); }

}  // namespace
}  // namespace slam
