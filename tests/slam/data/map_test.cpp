#include <gtest/gtest.h>

#include "map_fixture.h"

namespace slam {
namespace {

TEST(Map, CovisibilityWeightsCountSharedPoints) {
    test::MapFixture f(4, 200);
    const auto& kfs = f.map.keyframes();
    const KeyFrame& k0 = *kfs.at(0);
    const KeyFrame& k1 = *kfs.at(1);
    int shared = 0;
    for (const auto& mp : k1.mapPoints())
        if (mp && mp->isObservedBy(k0)) ++shared;
    EXPECT_EQ(k0.weight(k1), shared);
    EXPECT_EQ(k1.weight(k0), shared);
    // Ordered by weight, then id.
    const auto& cov = k0.covisibles();
    for (size_t i = 1; i < cov.size(); ++i) EXPECT_GE(k0.weight(*cov[i - 1]), k0.weight(*cov[i]));
}

TEST(Map, SpanningTreeParentIsStrongestEarlierConnection) {
    test::MapFixture f(4, 200);
    const auto& kfs = f.map.keyframes();
    EXPECT_EQ(kfs.at(0)->parent(), nullptr);
    for (uint64_t id = 1; id < 4; ++id) ASSERT_NE(kfs.at(id)->parent(), nullptr) << id;
}

// The map's first keyframe is the root whatever its id. After a rejected
// initial map the next initialisation's keyframes continue the ids (here 2,
// 3, ...): the first one used to take its partner as its parent (only id 0
// was taken for the root), making a cycle of two in the spanning tree, which
// a saved map then refused to load ("its chain of parents loops"), and it
// was neither fixed in local adjustments nor kept from culling.
TEST(Map, TheFirstKeyFrameIsTheRootAndStaysWhateverItsId) {
    test::MapFixture f(5, 300, 1, 2);
    const auto& kfs = f.map.keyframes();
    const KeyFramePtr origin = kfs.at(2);
    ASSERT_EQ(f.map.firstKeyFrame(), origin);
    EXPECT_TRUE(origin->isOrigin());
    EXPECT_EQ(origin->parent(), nullptr);
    for (uint64_t id = 3; id < 7; ++id) {
        EXPECT_FALSE(kfs.at(id)->isOrigin()) << id;
        // Every chain of parents ends at the origin.
        const KeyFrame* at = kfs.at(id).get();
        for (int steps = 0; at->parent() && steps < 10; ++steps) at = at->parent().get();
        EXPECT_EQ(at, origin.get()) << "keyframe " << id;
    }
    origin->setBad();
    EXPECT_FALSE(origin->isBad());
}

TEST(Map, BadKeyFrameDetachesPointsAndReparentsChildren) {
    test::MapFixture f(5, 300);
    auto kfs = f.map.keyframes();
    KeyFramePtr victim = kfs.at(2);
    std::vector<KeyFrame*> children;
    for (const auto& [id, c] : victim->children()) children.push_back(c);
    victim->setBad();
    EXPECT_TRUE(victim->isBad());
    for (const auto& [id, mp] : f.map.mapPoints()) EXPECT_FALSE(mp->isObservedBy(*victim));
    for (KeyFrame* c : children) {
        ASSERT_NE(c->parent(), nullptr);
        EXPECT_FALSE(c->parent()->isBad());
    }
    for (const auto& [id, kf] : kfs)
        if (kf != victim) {
            EXPECT_EQ(kf->weight(*victim), 0);
        }
    f.map.purgeBad();
    EXPECT_EQ(f.map.keyframes().count(2), 0u);
}

// A culled keyframe stays alive as long as frames are referenced to it (the
// trajectory follows it through the spanning tree), so it keeps only what
// that needs: its features go (about 120 kB at 1000 features), its pose
// through its parent stays.
TEST(Map, ACulledKeyFrameKeepsItsPoseThroughTheTreeButNotItsFeatures) {
    test::MapFixture f(5, 300);
    KeyFramePtr victim = f.map.keyframes().at(2);
    ASSERT_GT(victim->numFeatures(), 0);
    const SE3 before = victim->pose();
    victim->setBad();
    f.map.purgeBad();
    EXPECT_EQ(victim->numFeatures(), 0);
    EXPECT_TRUE(victim->mapPoints().empty());
    EXPECT_TRUE(victim->descriptors().empty());
    EXPECT_EQ(victim->grid().size(), 0u);
    ASSERT_NE(victim->parent(), nullptr);
    EXPECT_TRUE(keyFramePose(*victim).matrix().isApprox(before.matrix(), 1e-12));
    // The parent moves (an adjustment): the culled keyframe follows it.
    const SE3 shift(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5, 0, 0));
    victim->parent()->setPose(victim->parent()->pose() * shift);
    EXPECT_TRUE(keyFramePose(*victim).matrix().isApprox((before * shift).matrix(), 1e-12));
}

TEST(Map, PointWithTooFewViewsBecomesBad) {
    test::MapFixture f(3, 50);
    auto mp = f.map.mapPoints().at(1);  // point 1 is seen by all three keyframes
    ASSERT_EQ(mp->numObservations(), 3);
    mp->eraseObservation(*f.map.keyframes().at(2));
    EXPECT_TRUE(mp->isBad());  // monocular points need at least three views to live on after erasure
    for (const auto& [id, kf] : f.map.keyframes()) EXPECT_EQ(kf->mapPoint(1), nullptr);
}

// A point's descriptor is the one of its views with the least median
// distance to the others (ORB-SLAM2's rule), a copy held by the point;
// views of culled keyframes no longer count.
TEST(Map, ThePointDescriptorIsTheViewClosestToTheOthersAndACopy) {
    // Keyframes 0-3 see the point with 0x07, 0x01, 0x00, 0xFF in every
    // byte: distances 64 (0-1), 96 (0-2), 160 (0-3), 32 (1-2), 224 (1-3),
    // 256 (2-3); the medians (the second of four, with the view itself)
    // 64, 32, 32, 160: the first of the closest is keyframe 1's.
    test::MapFixture g(1, 1);  // camera and levels
    Map m;
    std::vector<KeyFramePtr> kfs;
    for (uint8_t b : {uint8_t{0x07}, uint8_t{0x01}, uint8_t{0x00}, uint8_t{0xFF}}) {
        KeyFrameData d;
        d.id = m.nextKeyFrameId();
        d.keysUn = {cv::KeyPoint(100.f, 100.f, 31.f)};
        d.descriptors = cv::Mat(1, 32, CV_8U, cv::Scalar(b));
        kfs.push_back(std::make_shared<KeyFrame>(d, g.camera, g.levels));
        m.addKeyFrame(kfs.back());
    }
    auto p = std::make_shared<MapPoint>(m.nextMapPointId(), Eigen::Vector3d(0, 0, 5), kfs[0]);
    for (const auto& kf : kfs) {
        p->addObservation(kf, 0);
        kf->setMapPoint(0, p);
    }
    m.addMapPoint(p);
    p->computeDistinctiveDescriptor();
    for (int i = 0; i < 32; ++i) ASSERT_EQ(p->descriptorData()[i], 0x01) << i;
    EXPECT_NE(p->descriptorData(), kfs[1]->descriptor(0));  // its own copy
    // Keyframe 1 culled: of 0x07, 0x00, 0xFF the medians are 96, 96, 160.
    kfs[1]->setBad();
    ASSERT_FALSE(p->isBad());
    p->computeDistinctiveDescriptor();
    for (int i = 0; i < 32; ++i) ASSERT_EQ(p->descriptorData()[i], 0x07) << i;
}

TEST(Map, ReplacementMovesObservations) {
    test::MapFixture f(3, 50);
    auto a = f.map.mapPoints().at(1);  // both seen by all three keyframes
    auto b = f.map.mapPoints().at(5);
    const int before = b->numObservations();
    a->replaceWith(b);
    EXPECT_TRUE(a->isBad());
    EXPECT_EQ(a->replacement(), b);
    EXPECT_EQ(b->numObservations(), before);  // same keyframes observed both
}

// purgeBad() visits only what was set bad since the last purge (culled
// points, replaced ones, culled keyframes), and those it drops exactly; the
// lists follow the objects when maps are swapped (loading) and a map
// cleared (a reset) forgets its objects, which set bad later record nothing.
TEST(Map, PurgeDropsExactlyWhatWasSetBadWhateverTheWay) {
    test::MapFixture f(5, 200);
    const size_t points = f.map.numMapPoints();
    f.map.mapPoints().at(3)->setBad();
    f.map.mapPoints().at(10)->replaceWith(f.map.mapPoints().at(20));
    const MapPointPtr fewViews = f.map.mapPoints().at(6);  // seen by keyframes 0, 3 and 4
    ASSERT_EQ(fewViews->numObservations(), 3);
    fewViews->eraseObservation(*f.map.keyframes().at(4));  // too few views left: bad
    ASSERT_TRUE(fewViews->isBad());
    const KeyFramePtr culled = f.map.keyframes().at(3);
    culled->setBad();
    std::vector<uint64_t> badBefore;
    for (const auto& [id, mp] : f.map.mapPoints())
        if (mp->isBad()) badBefore.push_back(id);
    f.map.purgeBad();
    for (const auto& [id, mp] : f.map.mapPoints()) EXPECT_FALSE(mp->isBad()) << "point " << id;
    EXPECT_EQ(f.map.numMapPoints(), points - badBefore.size());
    EXPECT_EQ(f.map.keyframes().count(3), 0u);
    EXPECT_EQ(f.map.numKeyFrames(), 4u);
    f.map.purgeBad();  // nothing new: nothing changes
    EXPECT_EQ(f.map.numMapPoints(), points - badBefore.size());

    Map other;
    other.swap(f.map);
    other.mapPoints().at(5)->setBad();
    other.keyframes().at(4)->setBad();
    f.map.purgeBad();
    other.purgeBad();
    EXPECT_EQ(other.mapPoints().count(5), 0u);
    EXPECT_EQ(other.keyframes().count(4), 0u);
    EXPECT_EQ(other.numKeyFrames(), 3u);

    const MapPointPtr survivor = other.mapPoints().begin()->second;
    const KeyFramePtr kept = other.keyframes().at(2);
    other.clear();
    EXPECT_TRUE(survivor->isBad());
    kept->setBad();  // a record still holds it after the reset
    other.purgeBad();
    EXPECT_EQ(other.numKeyFrames(), 0u);
}

}  // namespace
}  // namespace slam
