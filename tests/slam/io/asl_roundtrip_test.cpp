#include <gtest/gtest.h>

#include "io_test_util.h"
#include "slam/io/asl_writer.h"
#include "slam/io/euroc_sequence.h"
#include "slam/io/synthetic_sequence.h"

namespace slam {
namespace {

TEST(AslWriter, SyntheticSequenceReadsBackIdentically) {
    auto syn = SyntheticSequence::open("room_short?frames=12&seed=5&distort=1");
    ASSERT_TRUE(syn.ok());
    const Sequence& s = **syn;
    test::TempDir d;
    const std::string root = d / "room";
    ASSERT_TRUE(writeAslSequence(s, root).ok());
    auto back = openSequence(root);
    ASSERT_TRUE(back.ok()) << back.error().message;
    const Sequence& r = **back;
    EXPECT_NE(dynamic_cast<const EurocSequence*>(&r), nullptr);
    ASSERT_EQ(r.size(), s.size());
    EXPECT_EQ(r.camera().fx, s.camera().fx);
    EXPECT_EQ(r.camera().fy, s.camera().fy);
    EXPECT_EQ(r.camera().cx, s.camera().cx);
    EXPECT_EQ(r.camera().cy, s.camera().cy);
    EXPECT_EQ(r.camera().width, s.camera().width);
    EXPECT_EQ(r.camera().height, s.camera().height);
    EXPECT_EQ(r.camera().fps, s.camera().fps);
    EXPECT_EQ(r.camera().distortion, s.camera().distortion);
    for (size_t i = 0; i < s.size(); ++i) {
        EXPECT_EQ(r.timestampNs(i), s.timestampNs(i));
        EXPECT_EQ(r.timestamp(i), s.timestamp(i));
        EXPECT_EQ(cv::norm(r.image(i).value(), s.image(i).value(), cv::NORM_INF), 0.0) << i;
    }
    ASSERT_TRUE(r.groundTruth().has_value());
    const Trajectory& a = *r.groundTruth();
    const Trajectory& b = *s.groundTruth();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].timestamp, b[i].timestamp);
        EXPECT_LT((a[i].Twc.translation() - b[i].Twc.translation()).norm(), 1e-12);
        EXPECT_LT(a[i].Twc.rotation().angularDistance(b[i].Twc.rotation()), 1e-12);
    }
}

TEST(AslWriter, WritesARangeOfFrames) {
    auto syn = SyntheticSequence::open("room_short?frames=20");
    ASSERT_TRUE(syn.ok());
    test::TempDir d;
    ASSERT_TRUE(writeAslSequence(**syn, d / "part", 15, 10).ok());
    auto back = EurocSequence::open(d / "part");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ((*back)->size(), 5u);
    EXPECT_EQ((*back)->timestampNs(0), (*syn)->timestampNs(15));
    EXPECT_EQ((*back)->groundTruth()->size(), 5u);
    EXPECT_FALSE(writeAslSequence(**syn, d / "none", 20).ok());
}

}  // namespace
}  // namespace slam
