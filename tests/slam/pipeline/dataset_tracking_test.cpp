// End to end on the shared real sequences (skipped when absent). Bounds are
// set from measured runs with a margin (see the issue notes): EuRoC MH_05
// segment measured ~A m, KITTI 00 first 200 measured ~B m.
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
    const auto s = test::runSequence(**seq, config);
    std::printf("%s: %zu/%zu frames, %zu keyframes, ATE %.4f m, coverage %.3f, resets %d\n", folder.c_str(),
                s.trajectory.size(), s.frames, s.keyframes, s.ate, s.coverage, s.resets);
    EXPECT_GE(s.coverage, minCoverage);
    ASSERT_GE(s.ate, 0.0);
    EXPECT_LT(s.ate, maxAte);
}

TEST(DatasetTracking, EurocMH05Segment) { runDataset("euroc_MH_05_difficult_seg", 1000, 0.10, 0.95); }

TEST(DatasetTracking, Kitti00First200) { runDataset("kitti00_first200", 2000, 2.0, 0.95); }

}  // namespace
}  // namespace slam
