#include "slam/data/map_file.h"

#include "slam/data/durable_file.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <fstream>
#include <memory>
#include <thread>

#include "map_fixture.h"
#include "slam/feature/pyramid_geometry.h"
#include "slam/io/synthetic_sequence.h"

namespace slam {
namespace {

std::string tempPath(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("kpnslam_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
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
    const std::string bytes = readBytes(path);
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

// What a running system does in parts (the size, the payload into a buffer
// allocated beforehand, the checksum after) gives the bytes saveMap()
// writes, with loop edges, a culled keyframe and a bad point left out; the
// size is exact, so encodeMap() allocates once.
// A map file is read at once, into a buffer of its size; what is not a
// readable file is named, never thrown: a folder, a missing path, and a
// pipe (read as it comes) that carries a whole map or nothing.
TEST(MapFile, AFolderOrAMissingFileIsNamedAndAPipeIsReadAsItComes) {
    test::MapFixture f(3, 60);
    Map m;
    const std::string dir = tempPath("a-folder.map");
    std::filesystem::create_directories(dir);
    auto r = loadMap(dir, m, f.camera, f.levels, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, dir + ": is a folder, not a map file");
    r = loadMap(tempPath("missing.map"), m, f.camera, f.levels, 0);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("missing.map: cannot open map file"), std::string::npos);

    const std::string fifo = tempPath("piped.map");
    std::filesystem::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string bytes = encodeMap(f.map, f.camera, f.levels, 0);
    std::thread writer([&] {
        std::ofstream out(fifo, std::ios::binary);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    });
    r = loadMap(fifo, m, f.camera, f.levels, 0);
    writer.join();
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->keyframes, f.map.numKeyFrames());
    EXPECT_EQ(encodeMap(m, f.camera, f.levels, 0), bytes);
}

TEST(MapFile, ThePayloadSealedAfterwardsIsTheFileAndTheSizeIsExact) {
    test::MapFixture f(5, 150);
    std::vector<KeyFramePtr> kfs;
    for (const auto& [id, kf] : f.map.keyframes()) kfs.push_back(kf);
    kfs.back()->addLoopEdge(kfs.front());
    kfs.front()->addLoopEdge(kfs.back());
    kfs[2]->setBad();
    f.map.mapPoints().begin()->second->setBad();
    const std::string path = tempPath("sealed.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 77).ok());
    const std::string file = readBytes(path);
    EXPECT_EQ(encodedMapSize(f.map, f.camera), file.size());

    std::string bytes(file.size() * 2, 'x');
    const size_t capacity = bytes.capacity();
    encodeMapPayload(f.map, f.camera, f.levels, 77, bytes);
    EXPECT_EQ(bytes.capacity(), capacity);  // written into the buffer given
    sealMap(bytes);
    EXPECT_EQ(bytes, file);
    EXPECT_EQ(encodeMap(f.map, f.camera, f.levels, 77), file);
    std::string small;
    encodeMapPayload(f.map, f.camera, f.levels, 77, small);  // grows
    sealMap(small);
    EXPECT_EQ(small, file);
}

// A running save (SlamSystem::saveMap) holds the map still only for the
// payload without the keyframes' features, and writes those afterwards from
// buffers it shares with the keyframes. The bytes are the file's even when
// every keyframe is culled and the map torn down in between: what was held
// still is what gets written.
TEST(MapFile, FeaturesWrittenAfterTheLockGiveTheFileEvenWhenTheirKeyframesAreGone) {
    auto f = std::make_unique<test::MapFixture>(5, 150);
    f->map.keyframes().rbegin()->second->setBad();  // culled before: left out
    const std::string path = tempPath("deferred.map");
    ASSERT_TRUE(saveMap(path, f->map, f->camera, f->levels, 77).ok());
    const std::string file = readBytes(path);

    std::string bytes(file.size(), 'x');
    const size_t capacity = bytes.capacity();
    const DeferredFeatures later = encodeMapPayloadDeferred(f->map, f->camera, f->levels, 77, bytes);
    EXPECT_EQ(later.parts.size(), f->map.numKeyFrames() - 1);
    EXPECT_EQ(bytes.size(), file.size() - 8);
    // The holes are not written yet: they still hold the buffer's filler.
    ASSERT_FALSE(later.parts.empty());
    EXPECT_EQ(bytes[later.parts.front().offset], 'x');
    EXPECT_NE(bytes, file.substr(0, file.size() - 8));

    for (const auto& [id, kf] : f->map.keyframes())
        if (!kf->isBad()) kf->setBad();
    f.reset();  // the map, its keyframes and points: gone
    fillMapFeatures(later, bytes);
    EXPECT_EQ(bytes.capacity(), capacity);  // written in place
    sealMap(bytes);
    EXPECT_EQ(bytes, file);

    // Into a buffer too small, which grows.
    test::MapFixture g(5, 150);
    g.map.keyframes().rbegin()->second->setBad();
    std::string small;
    fillMapFeatures(encodeMapPayloadDeferred(g.map, g.camera, g.levels, 77, small), small);
    sealMap(small);
    EXPECT_EQ(small, file);
}

// The second part runs while tracking and mapping go on: culling keyframes
// (setBad() lets go of their features) meanwhile changes none of the bytes
// and, under ThreadSanitizer, races with nothing.
TEST(MapFile, FeaturesAreWrittenWhileKeyframesAreCulledOnAnotherThread) {
    test::MapFixture f(6, 400);
    const std::string expected = [&] {
        std::string b;
        encodeMapPayload(f.map, f.camera, f.levels, 5, b);
        return b;
    }();
    std::string bytes(expected.size(), '\0');
    const DeferredFeatures later = encodeMapPayloadDeferred(f.map, f.camera, f.levels, 5, bytes);
    std::thread writer([&] { fillMapFeatures(later, bytes); });
    for (const auto& [id, kf] : f.map.keyframes())
        if (!kf->isOrigin()) kf->setBad();
    f.map.purgeBad();
    writer.join();
    EXPECT_EQ(bytes, expected);
}

// Version 2 sums with the standard FNV-1a 64 (published test vectors);
// version 1 files, summed from a mistyped basis, still load; a version this
// build does not know is named as such, not as corruption.
TEST(MapFile, VersionOneFilesStillLoadAndTheChecksumIsStandardFnv1aFromVersionTwo) {
    EXPECT_EQ(mapFileChecksum("", 2), 0xcbf29ce484222325ull);
    EXPECT_EQ(mapFileChecksum("a", 2), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(mapFileChecksum("foobar", 2), 0x85944171f73967e8ull);
    EXPECT_NE(mapFileChecksum("foobar", 1), mapFileChecksum("foobar", 2));

    test::MapFixture f(3, 60);
    const std::string path = tempPath("v2.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 0).ok());
    const std::string bytes = readBytes(path);
    uint32_t version = 0;
    std::memcpy(&version, bytes.data() + 8, 4);
    EXPECT_EQ(version, kMapFileVersion);
    auto rewrite = [&](uint32_t v, uint32_t sumAs) {
        std::string b = bytes;
        std::memcpy(b.data() + 8, &v, 4);
        const uint64_t h = mapFileChecksum(std::string_view(b).substr(0, b.size() - 8), sumAs);
        std::memcpy(b.data() + b.size() - 8, &h, 8);
        std::string name = std::to_string(v);  // appended to, not concatenated: GCC 12's -Wrestrict misfires
        name += '-';
        name += std::to_string(sumAs);
        name += ".map";
        const std::string p = tempPath(name);
        std::ofstream(p, std::ios::binary) << b;
        return p;
    };
    Map v1;
    auto one = loadMap(rewrite(1, 1), v1, f.camera, f.levels, 0);
    ASSERT_TRUE(one.ok()) << one.error().message;
    EXPECT_EQ(one->version, 1u);
    EXPECT_EQ(v1.numKeyFrames(), f.map.numKeyFrames());
    Map wrongSum;
    auto mixed = loadMap(rewrite(1, 2), wrongSum, f.camera, f.levels, 0);
    ASSERT_FALSE(mixed.ok());
    EXPECT_NE(mixed.error().message.find("checksum mismatch"), std::string::npos) << mixed.error().message;
    Map v2;
    auto two = loadMap(rewrite(2, 2), v2, f.camera, f.levels, 0);
    ASSERT_TRUE(two.ok()) << two.error().message;
    EXPECT_EQ(two->version, 2u);
    Map future;
    const std::string p4 = rewrite(4, 2);
    auto four = loadMap(p4, future, f.camera, f.levels, 0);
    ASSERT_FALSE(four.ok());
    EXPECT_EQ(four.error().message, p4 + ": unsupported map file version 4 (this build reads 1 to 3)");
}

// Files before version 3 hold a feature found at pixel x of level l at
// x * 1.2^l (ORB-SLAM2's placement); loading moves it to where that pixel
// lies, (x + 0.5) * W0 / Wl - 0.5, as the extractor now places it: on the
// distorted image, where the pyramid was. A version 3 file loads as written,
// and a file made with other distortion coefficients is refused.
TEST(MapFile, FeaturesOfFilesBeforeVersionThreeMoveToWhereTheirLevelPixelsLie) {
    const CameraIntrinsics in = SyntheticSequence::defaultCamera(true);  // EuRoC's cam0
    for (const bool distorted : {false, true}) {
        SCOPED_TRACE(distorted ? "EuRoC distortion" : "no distortion");
        CameraIntrinsics ci = in;
        if (!distorted) ci.distortion = {0, 0, 0, 0, 0};
        const PinholeCamera camera = *PinholeCamera::create(ci);
        const ScaleLevels levels = ScaleLevels::fromParams(OrbParams{});
        // Level pixels spread over the image, at every level.
        struct Feature {
            int level;
            float x, y;  // level pixel
        };
        std::vector<Feature> features;
        for (int l = 0; l < levels.levels; ++l) {
            const int wl = pyramidLevelExtent(ci.width, levels.invScale[static_cast<size_t>(l)]);
            const int hl = pyramidLevelExtent(ci.height, levels.invScale[static_cast<size_t>(l)]);
            for (float fx : {0.1f, 0.5f, 0.9f})
                for (float fy : {0.15f, 0.85f})
                    features.push_back({l, std::round(fx * static_cast<float>(wl - 1)),
                                        std::round(fy * static_cast<float>(hl - 1))});
        }
        auto undistorted = [&](const std::vector<cv::Point2f>& raw) { return camera.undistortPoints(raw); };
        std::vector<cv::Point2f> oldRaw, newRaw;
        for (const Feature& ft : features) {
            const float s = levels.scale[static_cast<size_t>(ft.level)];
            oldRaw.emplace_back(ft.x * s, ft.y * s);
            const float inv = levels.invScale[static_cast<size_t>(ft.level)];
            newRaw.emplace_back(pyramidLevelToImage(ft.x, ci.width, pyramidLevelExtent(ci.width, inv)),
                                pyramidLevelToImage(ft.y, ci.height, pyramidLevelExtent(ci.height, inv)));
        }
        const std::vector<cv::Point2f> oldUn = undistorted(oldRaw), newUn = undistorted(newRaw);

        Map map;
        KeyFrameData d;
        d.id = map.nextKeyFrameId();
        d.descriptors = cv::Mat::zeros(static_cast<int>(features.size()), 32, CV_8U);
        for (size_t i = 0; i < features.size(); ++i)
            d.keysUn.emplace_back(oldUn[i], 31.f * levels.scale[static_cast<size_t>(features[i].level)], 10.f, 1.f,
                                  features[i].level);
        auto kf = std::make_shared<KeyFrame>(d, camera, levels);
        map.addKeyFrame(kf);
        map.setFirstKeyFrame(kf);
        std::string bytes = encodeMap(map, camera, levels, 0);
        Map asWritten;
        ASSERT_TRUE(parseMap(bytes, "v3", asWritten, camera, levels, 0).ok());
        const auto& kept = asWritten.keyframes().begin()->second->keysUn();
        for (size_t i = 0; i < features.size(); ++i) EXPECT_EQ(kept[i].pt, oldUn[i]) << i;

        const uint32_t two = 2;
        std::memcpy(bytes.data() + 8, &two, 4);
        const uint64_t h = mapFileChecksum(std::string_view(bytes).substr(0, bytes.size() - 8), 2);
        std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
        Map old;
        auto info = parseMap(bytes, "v2", old, camera, levels, 0);
        ASSERT_TRUE(info.ok()) << info.error().message;
        const auto& moved = old.keyframes().begin()->second->keysUn();
        double worst = 0;
        for (size_t i = 0; i < features.size(); ++i) {
            SCOPED_TRACE("level " + std::to_string(features[i].level) + " pixel " + std::to_string(features[i].x) +
                         ", " + std::to_string(features[i].y));
            if (features[i].level == 0) {
                EXPECT_EQ(moved[i].pt, oldUn[i]);
            }
            // The round trip through the lens model is exact to 0.002 px.
            EXPECT_NEAR(moved[i].pt.x, newUn[i].x, 0.005);
            EXPECT_NEAR(moved[i].pt.y, newUn[i].y, 0.005);
            EXPECT_EQ(moved[i].octave, features[i].level);
            worst = std::max(worst, static_cast<double>(cv::norm(moved[i].pt - oldUn[i])));
        }
        EXPECT_GT(worst, 1.0);  // level 7 moves by more than a pixel

        // A feature far outside the image (finite, so stored) overflows
        // when moved through the lens model: refused with the feature
        // named, nothing loaded.
        if (distorted) {
            Map far;
            KeyFrameData fd = d;
            fd.id = far.nextKeyFrameId();
            fd.keysUn[3].pt = {3e38f, 100.f};
            fd.keysUn[3].octave = 7;
            auto fk = std::make_shared<KeyFrame>(fd, camera, levels);
            far.addKeyFrame(fk);
            far.setFirstKeyFrame(fk);
            std::string fb = encodeMap(far, camera, levels, 0);
            std::memcpy(fb.data() + 8, &two, 4);
            const uint64_t fh = mapFileChecksum(std::string_view(fb).substr(0, fb.size() - 8), 2);
            std::memcpy(fb.data() + fb.size() - 8, &fh, 8);
            Map none;
            auto overflow = parseMap(fb, "far", none, camera, levels, 0);
            ASSERT_FALSE(overflow.ok());
            EXPECT_NE(overflow.error().message.find("feature 3: position is not finite once moved"), std::string::npos)
                << overflow.error().message;
            EXPECT_EQ(none.numKeyFrames(), 0u);
        }

        CameraIntrinsics other = ci;
        other.distortion[0] += 0.01;
        Map refused;
        auto wrong = parseMap(bytes, "v2", refused, *PinholeCamera::create(other), levels, 0);
        ASSERT_FALSE(wrong.ok());
        EXPECT_NE(wrong.error().message.find("distortion coefficient 0"), std::string::npos) << wrong.error().message;
        EXPECT_EQ(refused.numKeyFrames(), 0u);
    }
}

// A file another build (or a bug) wrote with a sound frame but inconsistent
// content: saveMap() writes whatever the map holds, so the cases are made by
// breaking a map in memory. Each is refused with the culprit named, and the
// map it was loaded into stays empty.
class MapFileContent : public ::testing::Test {
protected:
    test::MapFixture f{4, 80};

    std::string refusal() {
        const std::string path = tempPath("content.map");
        EXPECT_TRUE(saveMap(path, f.map, f.camera, f.levels, 0).ok());
        Map m;
        auto r = loadMap(path, m, f.camera, f.levels, 0);
        EXPECT_EQ(m.numKeyFrames(), 0u);
        EXPECT_EQ(m.numMapPoints(), 0u);
        if (r.ok()) return "loaded";
        EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
        return r.error().message;
    }
    const KeyFramePtr& kf(uint64_t id) { return f.map.keyframes().at(id); }
};

TEST_F(MapFileContent, ACycleInTheSpanningTreeIsRefused) {
    kf(1)->changeParent(kf(3));
    kf(3)->changeParent(kf(2));
    kf(2)->changeParent(kf(1));
    EXPECT_NE(refusal().find("chain of parents loops"), std::string::npos);
}

TEST_F(MapFileContent, ANonFinitePoseOrPositionIsRefused) {
    kf(2)->setPose(SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, std::nan(""), 0)));
    EXPECT_NE(refusal().find("keyframe 2: pose is not a finite rigid transformation"), std::string::npos);
    kf(2)->setPose(SE3());
    f.map.mapPoints().at(7)->setPosition(Eigen::Vector3d(1, 2, HUGE_VAL));
    EXPECT_NE(refusal().find("map point 7: position is not finite"), std::string::npos);
}

TEST_F(MapFileContent, AFeatureClaimedByTwoPointsIsRefused) {
    // Point 5 also claims the feature point 4 has in keyframe 0.
    const auto& p4 = f.map.mapPoints().at(4);
    const auto& p5 = f.map.mapPoints().at(5);
    p5->addObservation(kf(0), p4->indexIn(*kf(0)));
    EXPECT_NE(refusal().find("keyframe 0 feature 4 already belongs to map point 4"), std::string::npos);
}

TEST_F(MapFileContent, IdCountersBelowTheIdsAreRefused) {
    f.map.setNextIds(2, 1000);
    EXPECT_NE(refusal().find("keyframe 2: id not below the file's next keyframe id 2"), std::string::npos);
    f.map.setNextIds(100, 10);
    EXPECT_NE(refusal().find("map point 10: id not below"), std::string::npos);
}

// The oldest keyframe of a file is the map's origin and the root of its
// spanning tree. Files saved before the origin was marked could give it a
// parent when the map had been re-initialised (ids 2, 3, ... after a
// rejected initial map: 2's parent 3 and 3's parent 2); that parent is
// dropped, so such a file loads instead of being refused as a cycle.
TEST(MapFile, TheOldestKeyFrameLoadsAsTheRootOfTheTree) {
    test::MapFixture f(4, 80, 1, 2);
    const auto& kfs = f.map.keyframes();
    ASSERT_EQ(kfs.at(3)->parent(), kfs.at(2));
    kfs.at(2)->changeParent(kfs.at(3));  // what the old builds saved
    const std::string path = tempPath("reinitialised.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 0).ok());
    Map m;
    auto info = loadMap(path, m, f.camera, f.levels, 0);
    ASSERT_TRUE(info.ok()) << info.error().message;
    ASSERT_EQ(m.firstKeyFrame(), m.keyframes().at(2));
    EXPECT_TRUE(m.keyframes().at(2)->isOrigin());
    EXPECT_EQ(m.keyframes().at(2)->parent(), nullptr);
    EXPECT_EQ(m.keyframes().at(3)->parent(), m.keyframes().at(2));
}

TEST(MapFile, CulledKeyFramesAreNotSaved) {
    test::MapFixture f(4, 80);
    const KeyFramePtr culled = f.map.keyframes().at(2);
    culled->setBad();
    ASSERT_TRUE(f.map.keyframes().count(2));  // not purged yet
    const std::string path = tempPath("culled.map");
    ASSERT_TRUE(saveMap(path, f.map, f.camera, f.levels, 0).ok());
    Map m;
    auto info = loadMap(path, m, f.camera, f.levels, 0);
    ASSERT_TRUE(info.ok()) << info.error().message;
    EXPECT_EQ(info->keyframes, 3u);
    EXPECT_FALSE(m.keyframes().count(2));
    // Every loaded point has a reference that observes it, and every
    // observation is the keyframe's own association.
    for (const auto& [id, mp] : m.mapPoints()) {
        ASSERT_TRUE(mp->referenceKeyFrame()) << id;
        EXPECT_TRUE(mp->isObservedBy(*mp->referenceKeyFrame())) << id;
        for (const auto& [kid, o] : mp->observations()) EXPECT_EQ(o.keyframe->mapPoint(o.index), mp);
    }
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

TEST(DurableFile, ALargeFileGoesOutInPiecesEachCountedAndArrivesWhole) {
    // Two whole pieces and a tail, every byte distinct enough to catch a
    // piece written twice or skipped.
    std::string bytes(2 * kDurableChunk + 12345, '\0');
    std::mt19937 rng(7);
    for (char& b : bytes) b = static_cast<char>(rng());
    const std::string path = tempPath("large.bin");
    const uint64_t before = durableBytesWritten();
    ASSERT_TRUE(writeFileDurably(path, bytes).ok());
    EXPECT_EQ(durableBytesWritten() - before, bytes.size());
    EXPECT_TRUE(readBytes(path) == bytes);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    // A small file and an empty one count what they hold.
    ASSERT_TRUE(writeFileDurably(path, "0 1 2 3\n").ok());
    EXPECT_EQ(durableBytesWritten() - before, bytes.size() + 8);
    ASSERT_TRUE(writeFileDurably(path, "").ok());
    EXPECT_EQ(durableBytesWritten() - before, bytes.size() + 8);
    EXPECT_EQ(std::filesystem::file_size(path), 0u);
}

}  // namespace
}  // namespace slam
