#include "slam/data/map_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "map_fixture.h"

namespace slam {
namespace {

std::string tempPath(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("kpnslam_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

TEST(MapFile, RoundTripKeepsEverything) {
    test::MapFixture f(4, 120);
    const std::string path = tempPath("round.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 1234).ok());
    Map loaded;
    auto info = loadMap(path, loaded, f.camera, f.levels, 1234);
    ASSERT_TRUE(info.ok()) << info.error().message;
    EXPECT_EQ(info->keyframes, f.map.numKeyFrames());
    EXPECT_EQ(info->points, f.map.numMapPoints());
    EXPECT_EQ(loaded.peekNextKeyFrameId(), f.map.peekNextKeyFrameId());
    for (const auto& [id, kf] : f.map.keyframes()) {
        const auto& lk = loaded.keyframes().at(id);
        EXPECT_EQ(lk->pose().matrix(), kf->pose().matrix());
        EXPECT_EQ(lk->numFeatures(), kf->numFeatures());
        EXPECT_EQ(cv::norm(lk->descriptors(), kf->descriptors(), cv::NORM_HAMMING), 0.0);
        EXPECT_EQ(lk->trackedMapPoints(1), kf->trackedMapPoints(1));
        for (const auto& c : kf->covisibles()) EXPECT_EQ(lk->weight(*loaded.keyframes().at(c->id())), kf->weight(*c));
        EXPECT_EQ(lk->parent() ? lk->parent()->id() : 999u, kf->parent() ? kf->parent()->id() : 999u);
    }
    for (const auto& [id, mp] : f.map.mapPoints()) {
        const auto& lp = loaded.mapPoints().at(id);
        EXPECT_EQ(lp->position(), mp->position());
        EXPECT_EQ(lp->numObservations(), mp->numObservations());
    }
}

TEST(MapFile, CorruptTruncatedAndForeignFilesAreErrors) {
    test::MapFixture f(3, 60);
    const std::string path = tempPath("corrupt.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 7).ok());
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto tryLoad = [&](const std::string& content) {
        const std::string p = tempPath("variant.map");
        std::ofstream(p, std::ios::binary) << content;
        Map m;
        return loadMap(p, m, f.camera, f.levels, 0);
    };
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x5a;
    auto a = tryLoad(flipped);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find("checksum"), std::string::npos) << a.error().message;
    auto b = tryLoad(bytes.substr(0, bytes.size() / 3));
    EXPECT_FALSE(b.ok());
    auto c = tryLoad("%YAML:1.0\nnot a map\n");
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().message.find("not a kpnslam map"), std::string::npos) << c.error().message;
    Map m;
    auto d = loadMap(path, m, f.camera, f.levels, 8);
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.error().message.find("vocabulary"), std::string::npos);
    Map m2;
    auto e = loadMap(tempPath("missing.map"), m2, f.camera, f.levels, 0);
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("missing.map"), std::string::npos);
}

TEST(MapFile, FailedWriteKeepsPreviousFile) {
    test::MapFixture f(3, 60);
    const std::string path = tempPath("keep.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 1).ok());
    const auto size = std::filesystem::file_size(path);
    // A temporary that cannot be created (a folder in its place) fails the save...
    std::filesystem::create_directories(path + ".tmp");
    test::MapFixture g(5, 200);
    EXPECT_FALSE(saveMap(path, g.map, g.camera, g.levels, 1).ok());
    std::filesystem::remove_all(path + ".tmp");
    // ...and the previous map is intact.
    EXPECT_EQ(std::filesystem::file_size(path), size);
    Map m;
    EXPECT_TRUE(loadMap(path, m, f.camera, f.levels, 1).ok());
}

}  // namespace
}  // namespace slam
