// End to end on the built-in synthetic scene: exact ground truth, so the
// bounds are tight.
#include <gtest/gtest.h>

#include "run_helpers.h"

namespace slam {
namespace {

TEST(SyntheticTracking, RoomShortTrackedWithTightAte) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    const auto s = test::runSequence(**seq, SlamConfig{});
    std::printf("room_short: %zu/%zu frames in trajectory, %zu keyframes, ATE %.4f m, coverage %.3f\n",
                s.trajectory.size(), s.frames, s.keyframes, s.ate, s.coverage);
    EXPECT_EQ(s.resets, 0);
    // Monocular initialisation waits for parallax (initialised at frame 21
    // from frame 15); the frames seen meanwhile are localised against the map
    // afterwards, back to frame 2: 198/200 = 0.990 measured (180/200 without
    // that localisation), every frame after initialisation tracked.
    EXPECT_GE(s.coverage, 0.97);
    ASSERT_GE(s.ate, 0.0);
    // Metres, after Sim(3) alignment: measured 0.0078 (0.0098 before the
    // motion model started from the initial pair's motion).
    EXPECT_LT(s.ate, 0.015);
}

// TrackingParams::refRatio (slam-run --ref-ratio, daemon.ref_ratio)
// trades keyframes, and with them CPU, for accuracy. Measured on the first
// 100 frames: 26 keyframes, ATE 0.0033 m at 0.9; 12 keyframes, 0.0051 m at
// 0.75.
TEST(SyntheticTracking, LowerKeyframeRatioTakesFewerKeyframesAndStillTracks) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    SlamConfig sparse;
    sparse.tracking.refRatio = 0.75f;
    const auto dense = test::runSequence(**seq, SlamConfig{}, 100);
    const auto fewer = test::runSequence(**seq, sparse, 100);
    std::printf("room_short, 100 frames: ratio 0.9 %zu keyframes ATE %.4f m; 0.75 %zu keyframes ATE %.4f m\n",
                dense.keyframes, dense.ate, fewer.keyframes, fewer.ate);
    EXPECT_LT(fewer.keyframes, dense.keyframes * 3 / 4);
    EXPECT_EQ(fewer.resets, 0);
    EXPECT_EQ(fewer.trajectory.size(), dense.trajectory.size());
    ASSERT_GE(fewer.ate, 0.0);
    EXPECT_LT(fewer.ate, 0.015);
}

TEST(SyntheticTracking, RepeatedRunsGiveIdenticalTrajectories) {
    auto seq = openSequence("synthetic:room_short");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    const auto a = test::runSequence(**seq, SlamConfig{}, 80);
    const auto b = test::runSequence(**seq, SlamConfig{}, 80);
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
    ASSERT_GT(a.trajectory.size(), 40u);
    for (size_t i = 0; i < a.trajectory.size(); ++i) {
        EXPECT_EQ(a.trajectory[i].timestamp, b.trajectory[i].timestamp);
        EXPECT_EQ(a.trajectory[i].Twc.matrix(), b.trajectory[i].Twc.matrix()) << "frame " << i;
    }
}

}  // namespace
}  // namespace slam
