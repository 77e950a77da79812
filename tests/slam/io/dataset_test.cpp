// Readers on the shared real sequences (skipped when the data is absent).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "io_test_util.h"
#include "slam/io/asl_sensor.h"
#include "slam/io/euroc_sequence.h"
#include "slam/io/kitti_sequence.h"
#include "slam/io/sequence.h"

namespace slam {
namespace {

namespace fs = std::filesystem;

TEST(EurocDataset, LoadsV101MicroWithCalibrationAndCameraGroundTruth) {
    const std::string root = test::dataDir() + "/euroc_V1_01_easy_micro";
    KPNSLAM_REQUIRE_DATA(root);
    auto opened = openSequence(root);
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    const auto* seq = dynamic_cast<const EurocSequence*>(opened->get());
    ASSERT_NE(seq, nullptr);
    EXPECT_EQ(seq->name(), "euroc_V1_01_easy_micro");
    ASSERT_EQ(seq->size(), 95u);
    const CameraIntrinsics& c = seq->camera();
    EXPECT_DOUBLE_EQ(c.fx, 458.654);
    EXPECT_DOUBLE_EQ(c.fy, 457.296);
    EXPECT_DOUBLE_EQ(c.cx, 367.215);
    EXPECT_DOUBLE_EQ(c.cy, 248.375);
    EXPECT_EQ(c.width, 752);
    EXPECT_EQ(c.height, 480);
    EXPECT_DOUBLE_EQ(c.fps, 20.0);
    EXPECT_DOUBLE_EQ(c.distortion[0], -0.28340811);
    EXPECT_DOUBLE_EQ(c.distortion[3], 1.76187114e-05);
    EXPECT_NEAR(seq->bodyToCamera().translation().x(), -0.0216401454975, 1e-15);
    EXPECT_EQ(seq->timestampNs(0), 1403715273262142976);
    EXPECT_NEAR(seq->timestamp(1) - seq->timestamp(0), 0.050000128, 3e-7);  // doubles 0.24 us apart
    for (size_t i = 0; i < seq->size(); ++i) {
        auto img = seq->image(i);
        ASSERT_TRUE(img.ok()) << img.error().message;
        ASSERT_EQ(img->type(), CV_8UC1);
    }

    // 74 ground-truth rows at the stamps of frames 21..94; camera = body * T_BS.
    ASSERT_TRUE(seq->groundTruth().has_value());
    const Trajectory& gt = *seq->groundTruth();
    ASSERT_EQ(gt.size(), 74u);
    EXPECT_EQ(gt[0].timestamp, seq->timestamp(21));
    EXPECT_EQ(gt.back().timestamp, seq->timestamp(94));
    const SE3 body(Eigen::Quaterniond(0.4259596512, 0.6262011737, -0.5441421096, 0.361026079545),
                   Eigen::Vector3d(0.8687393558, 2.2070275302, 0.9257726725));
    Eigen::Matrix4d T_BS;
    T_BS << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008,
        0.0149672133247, 0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797,
        0.999660727178, 0.00981073058949, 0, 0, 0, 1;
    const Eigen::Matrix4d expected = body.matrix() * T_BS;
    EXPECT_LT((gt[0].Twc.matrix() - expected).norm(), 1e-9);
}

TEST(EurocDataset, LoadsTheMH05Segment) {
    const std::string root = test::dataDir() + "/euroc_MH_05_difficult_seg";
    KPNSLAM_REQUIRE_DATA(root);
    auto seq = openSequence(root);
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    ASSERT_EQ((*seq)->size(), 585u);
    for (size_t i = 1; i < (*seq)->size(); ++i)
        EXPECT_NEAR((*seq)->timestamp(i) - (*seq)->timestamp(i - 1), 0.05, 1e-6);
    ASSERT_TRUE((*seq)->groundTruth().has_value());
    EXPECT_EQ((*seq)->groundTruth()->size(), 22212u);
    for (size_t i : {0u, 292u, 584u}) {
        auto img = (*seq)->image(i);
        ASSERT_TRUE(img.ok()) << img.error().message;
        EXPECT_EQ(img->size(), cv::Size(752, 480));
    }
}

// The shared KITTI folder keeps KITTI's text files but the images only in
// its ASL copy; build the odometry layout from both in a scratch folder.
void makeKittiLayout(const std::string& src, const test::TempDir& d, const EurocSequence& asl) {
    const fs::path seq = d.path() / "sequences" / "00";
    fs::create_directories(seq / "image_0");
    fs::create_directories(d.path() / "poses");
    for (size_t i = 0; i < asl.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", i);
        fs::create_symlink(asl.imagePath(i), seq / "image_0" / name);
    }
    fs::copy_file(src + "/kitti_layout/sequences/00/times.txt", seq / "times.txt");
    fs::copy_file(src + "/kitti_layout/sequences/00/calib_P0_only.txt", seq / "calib.txt");
    fs::copy_file(src + "/kitti_layout/poses/00.txt", d.path() / "poses" / "00.txt");
}

TEST(KittiDataset, OdometryLayoutAgreesWithItsAslCopy) {
    const std::string src = test::dataDir() + "/kitti00_first200";
    KPNSLAM_REQUIRE_DATA(src);
    auto asl = EurocSequence::open(src);
    ASSERT_TRUE(asl.ok()) << asl.error().message;
    test::TempDir d;
    makeKittiLayout(src, d, **asl);
    auto opened = openSequence(d / "sequences/00");
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    const Sequence& k = **opened;
    ASSERT_NE(dynamic_cast<const KittiSequence*>(&k), nullptr);
    ASSERT_EQ(k.size(), 200u);
    ASSERT_EQ((*asl)->size(), 200u);
    EXPECT_DOUBLE_EQ(k.camera().fx, 718.856);
    EXPECT_DOUBLE_EQ(k.camera().fy, 718.856);
    EXPECT_DOUBLE_EQ(k.camera().cx, 607.1928);
    EXPECT_DOUBLE_EQ(k.camera().cy, 185.2157);
    EXPECT_EQ(k.camera().width, 1241);
    EXPECT_EQ(k.camera().height, 376);
    EXPECT_NEAR(k.camera().fps, 9.65, 0.05);
    EXPECT_EQ(k.camera().distortion, (std::array<double, 5>{0, 0, 0, 0, 0}));
    for (size_t i = 0; i < k.size(); ++i)  // the ASL copy has stamps 1e9 s + KITTI's
        EXPECT_NEAR((*asl)->timestamp(i) - 1e9, k.timestamp(i), 1e-6) << i;
    for (size_t i : {0u, 99u, 199u})
        EXPECT_EQ(cv::norm(k.image(i).value(), (*asl)->image(i).value(), cv::NORM_INF), 0.0);
    ASSERT_TRUE(k.groundTruth() && (*asl)->groundTruth());
    const Trajectory& a = *k.groundTruth();
    const Trajectory& b = *(*asl)->groundTruth();
    ASSERT_EQ(a.size(), 200u);
    ASSERT_EQ(b.size(), 200u);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_LT((a[i].Twc.translation() - b[i].Twc.translation()).norm(), 1e-5) << i;
        EXPECT_LT(a[i].Twc.rotation().angularDistance(b[i].Twc.rotation()), 1e-5) << i;
    }
    EXPECT_GT((a.back().Twc.translation() - a.front().Twc.translation()).norm(), 50.0);
}

}  // namespace
}  // namespace slam
