#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "../data/map_fixture.h"
#include "slam/module/global_bundle_adjustment.h"

namespace slam {
namespace {

// Mean reprojection error (pixels) over every observation of the map.
double meanReprojection(const test::MapFixture& f) {
    double sum = 0;
    int n = 0;
    for (const auto& [id, mp] : f.map.mapPoints()) {
        if (mp->isBad()) continue;
        for (const auto& [kid, o] : mp->observations()) {
            const auto& kp = o.keyframe->keysUn()[static_cast<size_t>(o.index)];
            const Eigen::Vector2d uv = f.camera.project(o.keyframe->pose() * mp->position());
            sum += (uv - Eigen::Vector2d(kp.pt.x, kp.pt.y)).norm();
            ++n;
        }
    }
    return n ? sum / n : 0.0;
}

// The fixture's map with its keyframes (except the first) and points
// disturbed, as drift and a pose-graph-only loop correction leave them.
void disturb(test::MapFixture& f, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (const auto& [id, kf] : f.map.keyframes()) {
        if (id == 0) continue;
        const Eigen::Quaterniond dq(Eigen::AngleAxisd(0.01 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()));
        kf->setPose(SE3(dq, Eigen::Vector3d(0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng))) * kf->pose());
    }
    for (const auto& [id, mp] : f.map.mapPoints())
        mp->setPosition(mp->position() + 0.03 * Eigen::Vector3d(n(rng), n(rng), n(rng)));
}

// A keyframe made after a job was copied, child of `parent`, with a point of
// its own (at depth 5 in front of it) that the job does not hold.
std::pair<KeyFramePtr, MapPointPtr> addChild(test::MapFixture& f, const KeyFramePtr& parent) {
    KeyFrameData d;
    d.id = f.map.nextKeyFrameId();
    d.frameId = 99;
    d.Tcw = SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY())), Eigen::Vector3d(0.1, 0, 0)) *
            parent->pose();
    d.keysUn.assign(1, cv::KeyPoint(320.f, 240.f, 31.f));
    d.descriptors = cv::Mat::zeros(1, 32, CV_8U);
    auto child = std::make_shared<KeyFrame>(d, f.camera, f.levels);
    f.map.addKeyFrame(child);
    child->changeParent(parent);
    auto point = std::make_shared<MapPoint>(f.map.nextMapPointId(), child->pose().inverse() * Eigen::Vector3d(0.1, 0.2, 5.0),
                                            child);
    point->addObservation(child, 0);
    child->setMapPoint(0, point);
    f.map.addMapPoint(point);
    return {child, point};
}

TEST(GlobalBundleAdjustment, RefinesEveryKeyFrameAndPointWithTheOldestFixed) {
    test::MapFixture f(6, 300, 3);
    disturb(f, 4);
    const double before = meanReprojection(f);
    const SE3 first = f.map.keyframes().at(0)->pose();

    const BaJob job = makeGlobalBaJob(f.map, f.levels, 5, 40, {});
    ASSERT_EQ(job.poses.size(), 6u);
    EXPECT_TRUE(job.global);
    EXPECT_EQ(job.applyAtFrame, 40u);
    EXPECT_TRUE(job.poses[0].fixed);
    for (size_t i = 1; i < job.poses.size(); ++i) EXPECT_FALSE(job.poses[i].fixed);
    EXPECT_EQ(job.points.size(), 300u);

    const BaSolution sol = solveBaJob(job);
    EXPECT_TRUE(sol.global);
    const GlobalBaMerge m = applyGlobalBa(f.map, f.levels, job, sol);
    EXPECT_EQ(m.adjustedKeyFrames, 5);
    EXPECT_EQ(m.adjustedPoints, 300);
    EXPECT_EQ(m.propagatedKeyFrames, 0);
    const double after = meanReprojection(f);
    EXPECT_GT(before, 2.0);
    EXPECT_LT(after, 0.05) << "before " << before;
    EXPECT_TRUE(f.map.keyframes().at(0)->pose().matrix().isApprox(first.matrix()));
}

// Wrong links, as a loop's fusion can make across the loop: in keyframe 3,
// ten pairs of points over 100 px apart swap their features. The
// kernel alone fits them; the second pass drops them and refines without
// them, and the merge erases them from the map.
TEST(GlobalBundleAdjustment, ObservationsStillWrongAfterTheKernelAreErasedFromTheMap) {
    auto run = [](int refineIterations) {
        test::MapFixture f(6, 300, 3);
        const KeyFramePtr kf = f.map.keyframes().at(3);
        std::vector<std::pair<MapPointPtr, int>> wrong;
        for (int a = 1, b = 151; wrong.size() < 20; ++a, ++b) {
            const MapPointPtr pa = kf->mapPoint(a), pb = kf->mapPoint(b);
            if (!pa || !pb) continue;  // keyframe 3 sees three points in four
            const cv::Point2f d = kf->keysUn()[static_cast<size_t>(a)].pt - kf->keysUn()[static_cast<size_t>(b)].pt;
            if (std::hypot(d.x, d.y) < 100.f) continue;
            pa->eraseObservation(*kf);
            pb->eraseObservation(*kf);
            kf->setMapPoint(b, pa);
            pa->addObservation(kf, b);
            kf->setMapPoint(a, pb);
            pb->addObservation(kf, a);
            wrong.emplace_back(pa, b);
            wrong.emplace_back(pb, a);
        }
        disturb(f, 4);
        GlobalBaParams params;
        params.refineIterations = refineIterations;
        const BaJob job = makeGlobalBaJob(f.map, f.levels, 5, 40, params);
        const GlobalBaMerge m = applyGlobalBa(f.map, f.levels, job, solveBaJob(job));
        int stillLinked = 0;
        for (const auto& [mp, index] : wrong) stillLinked += mp->indexIn(*kf) == index ? 1 : 0;
        return std::make_tuple(m.outliers, stillLinked, meanReprojection(f));
    };
    const auto [outliers, linked, error] = run(GlobalBaParams{}.refineIterations);
    EXPECT_EQ(outliers, 20);
    EXPECT_EQ(linked, 0);
    EXPECT_LT(error, 0.05);
    // One pass (ORB-SLAM2's) reports the same outliers after it, but the
    // points were fitted to them: the other views are off by more.
    const auto [outliersOnePass, linkedOnePass, errorOnePass] = run(0);
    std::printf("mean reprojection error of the remaining views: %.3f px after two passes, %.3f after one\n", error,
                errorOnePass);
    EXPECT_EQ(outliersOnePass, 20);
    EXPECT_GT(errorOnePass, 2 * error);
}

// Keyframes and points created while the adjustment was in flight follow the
// correction of their parent / reference keyframe rigidly.
TEST(GlobalBundleAdjustment, MergePropagatesToWhatWasCreatedMeanwhile) {
    test::MapFixture f(6, 300, 5);
    disturb(f, 6);
    const BaJob job = makeGlobalBaJob(f.map, f.levels, 5, 40, {});
    const BaSolution sol = solveBaJob(job);

    const KeyFramePtr parent = f.map.keyframes().at(5);
    const auto [child, point] = addChild(f, parent);
    const SE3 relBefore = child->pose() * parent->pose().inverse();
    const SE3 childBefore = child->pose();

    const GlobalBaMerge m = applyGlobalBa(f.map, f.levels, job, sol);
    EXPECT_EQ(m.propagatedKeyFrames, 1);
    EXPECT_EQ(m.propagatedPoints, 1);
    const SE3 relAfter = child->pose() * parent->pose().inverse();
    EXPECT_TRUE(relAfter.matrix().isApprox(relBefore.matrix(), 1e-9));
    EXPECT_FALSE(child->pose().matrix().isApprox(childBefore.matrix(), 1e-6)) << "the parent moved, so must the child";
    const Eigen::Vector3d inCamera = child->pose() * point->position();
    EXPECT_NEAR((inCamera - Eigen::Vector3d(0.1, 0.2, 5.0)).norm(), 0.0, 1e-9);
}

// A local adjustment applied some frames after its copy (the lag) moves what
// was built on the old poses meanwhile, as the global merge does; keyframes
// and points that existed at the copy but were not in the job stay put.
TEST(LocalBundleAdjustment, ApplyingMovesWhatWasCreatedWhileInFlight) {
    for (const bool propagate : {true, false}) {
        SCOPED_TRACE(propagate ? "propagating" : "not propagating");
        test::MapFixture f(6, 300, 8);
        disturb(f, 9);
        // A local job: keyframes 0 and 1 fixed, the rest free.
        BaJob job = makeGlobalBaJob(f.map, f.levels, 5, 40, {});
        job.global = false;
        job.poses[1].fixed = true;
        job.firstNewKeyFrameId = f.map.peekNextKeyFrameId();
        job.firstNewPointId = f.map.peekNextMapPointId();
        const BaSolution sol = solveBaJob(job);

        const KeyFramePtr parent = f.map.keyframes().at(4);
        const auto [child, point] = addChild(f, parent);
        // Created meanwhile too, but the child of a fixed keyframe.
        const KeyFramePtr fixedParent = f.map.keyframes().at(1);
        const auto [still, stillPoint] = addChild(f, fixedParent);
        const SE3 relBefore = child->pose() * parent->pose().inverse();
        const SE3 childBefore = child->pose(), stillBefore = still->pose();
        const Eigen::Vector3d stillPointBefore = stillPoint->position();

        LocalMappingParams params;
        params.propagateLocalBa = propagate;
        LocalMapping mapping(f.map, f.levels, params);
        mapping.apply(job, sol);
        EXPECT_TRUE(parent->pose().matrix().isApprox(sol.poses[4].Tcw.matrix(), 1e-12));
        EXPECT_TRUE(still->pose().matrix().isApprox(stillBefore.matrix(), 1e-12));
        EXPECT_TRUE(stillPoint->position().isApprox(stillPointBefore, 1e-12));
        if (propagate) {
            EXPECT_EQ(mapping.totals().propagatedKeyFrames, 1);
            EXPECT_EQ(mapping.totals().propagatedPoints, 1);
            const SE3 relAfter = child->pose() * parent->pose().inverse();
            EXPECT_TRUE(relAfter.matrix().isApprox(relBefore.matrix(), 1e-9));
            EXPECT_FALSE(child->pose().matrix().isApprox(childBefore.matrix(), 1e-6));
            EXPECT_NEAR((child->pose() * point->position() - Eigen::Vector3d(0.1, 0.2, 5.0)).norm(), 0.0, 1e-9);
        } else {
            EXPECT_EQ(mapping.totals().propagatedKeyFrames, 0);
            EXPECT_TRUE(child->pose().matrix().isApprox(childBefore.matrix(), 1e-12));
        }
    }
}

// The lag grows with the job and the camera's rate, never below the fixed
// one, and is the fixed one alone when no solver rate is given.
TEST(GlobalBundleAdjustment, TheLagCoversTheSolveAtTheGivenRateAndAtLeastTheFixedOne) {
    EXPECT_EQ(globalBaLagFrames(60000, 20.0, 20, 0.0), 20u);
    EXPECT_EQ(globalBaLagFrames(1000, 20.0, 20, 8000.0), 20u);
    EXPECT_EQ(globalBaLagFrames(60000, 20.0, 20, 8000.0), 150u);  // 7.5 s at 20 Hz
    EXPECT_EQ(globalBaLagFrames(60001, 20.0, 20, 8000.0), 151u);
    EXPECT_EQ(globalBaLagFrames(60000, 10.0, 20, 8000.0), 75u);   // the same 7.5 s at 10 Hz
    EXPECT_EQ(globalBaLagFrames(2000000, 20.0, 20, 8000.0), 5000u);
    EXPECT_EQ(globalBaLagFrames(60000, 0.0, 20, 8000.0), 20u);    // no camera rate: the fixed lag
    EXPECT_EQ(globalBaLagFrames(0, 20.0, 0, 8000.0), 1u);         // never in the frame that made it
}

TEST(GlobalBundleAdjustment, NoJobForAMapOfOneKeyFrame) {
    test::MapFixture f(1, 50, 7);
    EXPECT_TRUE(makeGlobalBaJob(f.map, f.levels, 0, 10, {}).poses.empty());
}

}  // namespace
}  // namespace slam
