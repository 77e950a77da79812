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
    // Metres, after Sim(3) alignment: measured 0.0098 (0.0094 over the 180
    // frames without the localised ones).
    EXPECT_LT(s.ate, 0.015);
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
