#include <gtest/gtest.h>

#include "io_test_util.h"
#include "slam/io/orbslam_settings.h"
#include "slam/io/synthetic_sequence.h"

namespace slam {
namespace {

using test::contains;
using test::TempDir;
using test::writeFile;

std::string config(const std::string& name) {
    return test::sourceDir() + "/config/camera/" + name;
}

TEST(OrbSlamSettings, ReadsTheShippedEurocFile) {
    auto s = readOrbSlamSettings(config("euroc.yaml"));
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_DOUBLE_EQ(s->camera.fx, 458.654);
    EXPECT_DOUBLE_EQ(s->camera.cy, 248.375);
    EXPECT_DOUBLE_EQ(s->camera.distortion[0], -0.28340811);
    EXPECT_DOUBLE_EQ(s->camera.distortion[3], 1.76187114e-05);
    EXPECT_DOUBLE_EQ(s->camera.distortion[4], 0.0);
    EXPECT_EQ(s->camera.width, 752);
    EXPECT_EQ(s->camera.height, 480);
    EXPECT_DOUBLE_EQ(s->camera.fps, 20.0);
    EXPECT_EQ(s->orb.nFeatures, 1000);
    EXPECT_FLOAT_EQ(s->orb.scaleFactor, 1.2f);
    EXPECT_EQ(s->orb.nLevels, 8);
    EXPECT_EQ(s->orb.iniThFAST, 20);
    EXPECT_EQ(s->orb.minThFAST, 7);
}

TEST(OrbSlamSettings, ReadsTheShippedKittiAndSyntheticFiles) {
    auto k = readOrbSlamSettings(config("kitti00-02.yaml"));
    ASSERT_TRUE(k.ok()) << k.error().message;
    EXPECT_EQ(k->orb.nFeatures, 2000);
    EXPECT_DOUBLE_EQ(k->camera.fx, 718.856);
    EXPECT_EQ(k->camera.width, 1241);
    auto s = readOrbSlamSettings(config("synthetic.yaml"));
    ASSERT_TRUE(s.ok()) << s.error().message;
    const CameraIntrinsics c = SyntheticSequence::defaultCamera(false);
    EXPECT_DOUBLE_EQ(s->camera.fx, c.fx);
    EXPECT_DOUBLE_EQ(s->camera.fy, c.fy);
    EXPECT_DOUBLE_EQ(s->camera.cx, c.cx);
    EXPECT_DOUBLE_EQ(s->camera.cy, c.cy);
    EXPECT_EQ(s->camera.width, c.width);
    EXPECT_DOUBLE_EQ(s->camera.fps, c.fps);
}

// ORB-SLAM2's original EuRoC.yaml has no image size: it comes from the sequence.
const char* kNoSize = R"(%YAML:1.0
Camera.fx: 458.654
Camera.fy: 457.296
Camera.cx: 367.215
Camera.cy: 248.375
Camera.k1: -0.28340811
Camera.k2: 0.07395907
Camera.p1: 0.00019359
Camera.p2: 1.76187114e-05
Camera.fps: 20.0
Camera.RGB: 1
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
Viewer.PointSize: 2
)";

TEST(OrbSlamSettings, TakesTheImageSizeFromTheSequence) {
    TempDir d;
    writeFile(d / "s.yaml", kNoSize);
    auto none = readOrbSlamSettings(d / "s.yaml");
    ASSERT_FALSE(none.ok());
    EXPECT_TRUE(contains(none.error().message, "Camera.width")) << none.error().message;
    CameraIntrinsics seq;
    seq.width = 752;
    seq.height = 480;
    auto s = readOrbSlamSettings(d / "s.yaml", seq);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->camera.width, 752);
    EXPECT_EQ(s->camera.height, 480);
}

TEST(OrbSlamSettings, ErrorsNameFileAndKey) {
    struct Case {
        std::string from, to, key;
    };
    const Case cases[] = {
        {"Camera.fy: 457.296\n", "", "Camera.fy"},                   // missing
        {"Camera.fx: 458.654", "Camera.fx: -458.654", "Camera.fx"},  // range
        {"ORBextractor.nLevels: 8", "ORBextractor.nLevels: 0", "ORBextractor.nLevels"},
        {"ORBextractor.nFeatures: 1000", "ORBextractor.nFeatures: 10.5", "ORBextractor.nFeatures"},
        {"ORBextractor.scaleFactor: 1.2", "ORBextractor.scaleFactor: 1.0",
         "ORBextractor.scaleFactor"},
        {"ORBextractor.minThFAST: 7", "ORBextractor.minThFAST: 30", "ORBextractor.minThFAST"},
        {"Camera.fps: 20.0", "Camera.fps: fast", "Camera.fps"},
        {"Camera.RGB: 1", "Camera.RGB: 1\nCamera.fxx: 3", "Camera.fxx"},  // typo
        {"Camera.cx: 367.215", "Camera.cx: 900.0", "Camera.cx"},          // outside the image
    };
    for (const Case& c : cases) {
        std::string text = kNoSize;
        text.replace(text.find(c.from), c.from.size(), c.to);
        text += "Camera.width: 752\nCamera.height: 480\n";
        TempDir d;
        writeFile(d / "bad.yaml", text);
        auto s = readOrbSlamSettings(d / "bad.yaml");
        ASSERT_FALSE(s.ok()) << c.to;
        EXPECT_TRUE(contains(s.error().message, "bad.yaml")) << s.error().message;
        EXPECT_TRUE(contains(s.error().message, "'" + c.key + "'")) << s.error().message;
    }
}

TEST(OrbSlamSettings, UnreadableFilesAreErrors) {
    TempDir d;
    auto missing = readOrbSlamSettings(d / "none.yaml");
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(contains(missing.error().message, "none.yaml"));
    writeFile(d / "broken.yaml", "%YAML:1.0\nCamera.fx: [1, 2\n");
    auto broken = readOrbSlamSettings(d / "broken.yaml");
    ASSERT_FALSE(broken.ok());
    EXPECT_TRUE(contains(broken.error().message, "broken.yaml"));
}

// OpenCV 4.6's FileStorage never returned on these 87 bytes (found by
// tests/fuzz/fuzz_dataset_files); the reader now parses with yaml-cpp.
TEST(OrbSlamSettings, AFileThatHungOpenCvsParserIsAnError) {
    TempDir d;
    const std::string bytes(
        "%YAML:1.0\n----------------- \000--------\252----------#\n \260---O\nRB Ex\321nFeat],er.Viewpoint pORX",
        87);
    writeFile(d / "hang.yaml", bytes);
    auto r = readOrbSlamSettings(d / "hang.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, "hang.yaml")) << r.error().message;
}

}  // namespace
}  // namespace slam
