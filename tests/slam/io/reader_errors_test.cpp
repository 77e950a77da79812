// Malformed dataset files: every error names the file (and line) at fault.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "io_test_util.h"
#include "slam/io/euroc_sequence.h"
#include "slam/io/kitti_sequence.h"
#include "slam/io/sequence.h"

namespace slam {
namespace {

using test::contains;
using test::TempDir;
using test::writeFile;

const char* kSensor = R"(%YAML:1.0
sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [1.0, 0.0, 0.0, 0.1,
         0.0, 1.0, 0.0, 0.2,
         0.0, 0.0, 1.0, 0.3,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 20
resolution: [64, 48]
camera_model: pinhole
intrinsics: [50.0, 51.0, 32.0, 24.0] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.1, 0.01, 0.001, 0.002]
)";

// A 3-frame ASL folder; tests then break one piece of it.
void makeAsl(const TempDir& d, const std::string& csv, const std::string& sensor = kSensor) {
    writeFile(d / "mav0/cam0/sensor.yaml", sensor);
    writeFile(d / "mav0/cam0/data.csv", csv);
    const cv::Mat img(48, 64, CV_8UC1, cv::Scalar(7));
    for (const char* n : {"100", "200", "300"}) {
        std::filesystem::create_directories(d / "mav0/cam0/data");
        cv::imwrite(d / (std::string("mav0/cam0/data/") + n + ".png"), img);
    }
}

const char* kGoodCsv = "#timestamp [ns],filename\n100,100.png\n200,200.png\n300,300.png\n";

TEST(EurocReader, ReadsAWellFormedFolder) {
    TempDir d;
    makeAsl(d, kGoodCsv);
    writeFile(d / "mav0/state_groundtruth_estimate0/data.csv",
              "#t,px,py,pz,qw,qx,qy,qz\n100,1,2,3,1,0,0,0\n200,1.5,2,3,0.7071067811865476,0,0,0."
              "7071067811865476\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    EXPECT_EQ((*seq)->size(), 3u);
    EXPECT_EQ((*seq)->timestampNs(1), 200);
    EXPECT_DOUBLE_EQ((*seq)->timestamp(2), 300e-9);
    EXPECT_DOUBLE_EQ((*seq)->camera().fx, 50.0);
    EXPECT_DOUBLE_EQ((*seq)->camera().distortion[3], 0.002);
    EXPECT_EQ((*seq)->camera().width, 64);
    auto img = (*seq)->image(0);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->type(), CV_8UC1);
    EXPECT_EQ(img->at<uint8_t>(5, 5), 7);
    // Camera ground truth = body pose * T_BS.
    ASSERT_TRUE((*seq)->groundTruth().has_value());
    const SE3& second = (*(*seq)->groundTruth())[1].Twc;
    EXPECT_NEAR((second.translation() - Eigen::Vector3d(1.5 - 0.2, 2 + 0.1, 3.3)).norm(), 0.0,
                1e-12);
    EXPECT_FALSE((*seq)->image(3).ok());
}

TEST(EurocReader, WrongFieldCountNamesFileAndLine) {
    TempDir d;
    makeAsl(d, "#timestamp [ns],filename\n100,100.png\n200,200.png,extra\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "data.csv:3")) << seq.error().message;
    EXPECT_TRUE(contains(seq.error().message, "expected 2 fields, found 3")) << seq.error().message;
}

TEST(EurocReader, NonNumericTimestampNamesLine) {
    TempDir d;
    makeAsl(d, "#timestamp [ns],filename\n100,100.png\n\n2x0,200.png\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "data.csv:4")) << seq.error().message;
    EXPECT_TRUE(contains(seq.error().message, "'2x0'")) << seq.error().message;
}

TEST(EurocReader, NonMonotonicTimestampsNameLine) {
    TempDir d;
    makeAsl(d, "#timestamp [ns],filename\n100,100.png\n300,300.png\n200,200.png\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "data.csv:4")) << seq.error().message;
    EXPECT_TRUE(contains(seq.error().message, "not after")) << seq.error().message;
}

TEST(EurocReader, MissingImageNamesThePath) {
    TempDir d;
    makeAsl(d, "#timestamp [ns],filename\n100,100.png\n400,400.png\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "mav0/cam0/data/400.png")) << seq.error().message;
}

TEST(EurocReader, UndecodableImageNamesTheFile) {
    TempDir d;
    makeAsl(d, kGoodCsv);
    writeFile(d / "mav0/cam0/data/200.png", "not a png");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    auto img = (*seq)->image(1);
    ASSERT_FALSE(img.ok());
    EXPECT_TRUE(contains(img.error().message, "200.png: cannot decode")) << img.error().message;
}

TEST(EurocReader, WrongImageSizeIsAnError) {
    TempDir d;
    makeAsl(d, kGoodCsv);
    cv::imwrite(d / "mav0/cam0/data/300.png", cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_TRUE(seq.ok());
    auto img = (*seq)->image(2);
    ASSERT_FALSE(img.ok());
    EXPECT_TRUE(contains(img.error().message, "10x10")) << img.error().message;
}

TEST(EurocReader, BadCalibrationNamesTheKey) {
    struct Case {
        std::string from, to, key;
    };
    const Case cases[] = {
        {"intrinsics: [50.0, 51.0, 32.0, 24.0]", "intrinsics: [50.0, 51.0, 32.0]", "intrinsics"},
        {"intrinsics: [50.0, 51.0, 32.0, 24.0]", "", "intrinsics"},
        {"resolution: [64, 48]", "resolution: [64, -48]", "resolution"},
        {"0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.5, 1.0]", "T_BS"},
        {"1.0, 0.0, 0.0, 0.1", "2.0, 0.0, 0.0, 0.1", "T_BS"},
        {"radial-tangential", "equidistant", "distortion_model"},
        {"rate_hz: 20", "rate_hz: fast", "rate_hz"},
        // Beyond int (tests/fuzz/fuzz_dataset_files found the cast) and infinite.
        {"resolution: [64, 48]", "resolution: [4e80, 48]", "resolution"},
        {"rate_hz: 20", "rate_hz: .inf", "rate_hz"},
        {"intrinsics: [50.0, 51.0, 32.0, 24.0]", "intrinsics: [50.0, 51.0, 99.0, 24.0]", "cx"},
    };
    for (const Case& c : cases) {
        std::string sensor = kSensor;
        sensor.replace(sensor.find(c.from), c.from.size(), c.to);
        TempDir d;
        makeAsl(d, kGoodCsv, sensor);
        auto seq = EurocSequence::open(d.path().string());
        ASSERT_FALSE(seq.ok()) << c.to;
        EXPECT_TRUE(contains(seq.error().message, "sensor.yaml")) << seq.error().message;
        EXPECT_TRUE(contains(seq.error().message, c.key)) << seq.error().message;
    }
}

TEST(EurocReader, BadGroundTruthRowNamesLine) {
    TempDir d;
    makeAsl(d, kGoodCsv);
    writeFile(d / "mav0/state_groundtruth_estimate0/data.csv",
              "#t\n100,1,2,3,1,0,0,0\n200,1,2,3,1,0,0\n");
    auto seq = EurocSequence::open(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "state_groundtruth_estimate0/data.csv:3"))
        << seq.error().message;
}

void makeKitti(const TempDir& d, const std::string& calib, size_t images = 3) {
    const std::string seq = d / "sequences/05";
    writeFile(seq + "/times.txt", "0.0\n0.1\n0.2\n");
    writeFile(seq + "/calib.txt", calib);
    std::filesystem::create_directories(seq + "/image_0");
    for (size_t i = 0; i < images; ++i)
        cv::imwrite(seq + "/image_0/00000" + std::to_string(i) + ".png",
                    cv::Mat(40, 60, CV_8UC1, cv::Scalar(1)));
    writeFile(d / "poses/05.txt",
              "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
}

const char* kCalib = "P0: 50 0 30 0 0 50 20 0 0 0 1 0\nP1: 50 0 30 -20 0 50 20 0 0 0 1 0\n";

TEST(KittiReader, ReadsAWellFormedFolder) {
    TempDir d;
    makeKitti(d, kCalib);
    auto seq = openSequence(d / "sequences/05");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    EXPECT_EQ((*seq)->size(), 3u);
    EXPECT_EQ((*seq)->camera().width, 60);
    EXPECT_DOUBLE_EQ((*seq)->camera().cy, 20.0);
    EXPECT_NEAR((*seq)->camera().fps, 10.0, 1e-9);
    ASSERT_TRUE((*seq)->groundTruth().has_value());
    EXPECT_DOUBLE_EQ((*(*seq)->groundTruth())[2].Twc.translation().x(), 2.0);
}

TEST(KittiReader, BadCalibrationNamesFileAndLine) {
    TempDir d;
    makeKitti(d, "P0: 50 0 30 0 0 50 20 0 0 0 1\n");
    auto seq = KittiSequence::open(d / "sequences/05");
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "calib.txt:1")) << seq.error().message;
}

TEST(KittiReader, ALineOfSeparatorsInTheCalibrationIsSkippedLikeAnyOtherLine) {
    TempDir d;
    makeKitti(d, std::string(" , \n") + kCalib);
    auto seq = KittiSequence::open(d / "sequences/05");
    ASSERT_TRUE(seq.ok()) << seq.error().message;
    EXPECT_DOUBLE_EQ((*seq)->camera().cy, 20.0);
}

TEST(KittiReader, MissingImageNamesThePath) {
    TempDir d;
    makeKitti(d, kCalib, 2);
    auto seq = KittiSequence::open(d / "sequences/05");
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "image_0/000002.png")) << seq.error().message;
}

TEST(OpenSequence, RejectsUnknownLayouts) {
    TempDir d;
    auto seq = openSequence(d.path().string());
    ASSERT_FALSE(seq.ok());
    EXPECT_TRUE(contains(seq.error().message, "not a recognised sequence"));
    EXPECT_FALSE(openSequence(d / "absent").ok());
    auto syn = openSequence("synthetic:room_lop");
    ASSERT_FALSE(syn.ok());
    EXPECT_TRUE(contains(syn.error().message, "room_lop"));
}

}  // namespace
}  // namespace slam
