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
    // Monocular initialisation waits for parallax: about the first second
    // (20 of 200 frames) has no pose; every frame after it must be tracked.
    EXPECT_GE(s.coverage, 0.88);
    ASSERT_GE(s.ate, 0.0);
    EXPECT_LT(s.ate, 0.015);  // metres, after Sim(3) alignment (measured 0.005)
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
