#pragma once
// A small synthetic map: keyframes on a line looking at a cloud of points,
// every point observed by the keyframes that see it (exact projections).

#include <random>

#include "slam/camera/pinhole_camera.h"
#include "slam/data/map.h"

namespace slam::test {

struct MapFixture {
    PinholeCamera camera = *PinholeCamera::create([] {
        CameraIntrinsics in;
        in.fx = in.fy = 400;
        in.cx = 320;
        in.cy = 240;
        in.width = 640;
        in.height = 480;
        return in;
    }());
    ScaleLevels levels = ScaleLevels::fromParams(OrbParams{});
    Map map;

    // `firstId`: the first keyframe's id (a map re-initialised after a
    // rejected initial map continues the ids).
    explicit MapFixture(int keyframes = 5, int points = 300, unsigned seed = 1, uint64_t firstId = 0) {
        map.setNextIds(firstId, 0);
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> ux(-2, 2), uz(4, 8);
        std::uniform_int_distribution<int> byte(0, 255);
        std::vector<Eigen::Vector3d> P;
        for (int i = 0; i < points; ++i) P.emplace_back(ux(rng), ux(rng) * 0.75, uz(rng));
        std::vector<KeyFramePtr> kfs;
        for (int k = 0; k < keyframes; ++k) {
            KeyFrameData d;
            d.id = map.nextKeyFrameId();
            d.frameId = static_cast<uint64_t>(k) * 5;
            d.timestamp = 0.25 * k;
            d.Tcw = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.2 * k, 0, 0));
            d.descriptors = cv::Mat(points, 32, CV_8U);
            for (int i = 0; i < points; ++i) {
                const Eigen::Vector2d uv = camera.project(d.Tcw * P[static_cast<size_t>(i)]);
                cv::KeyPoint kp(static_cast<float>(uv.x()), static_cast<float>(uv.y()), 31.f, 0.f, 1.f, i % 3);
                d.keysUn.push_back(kp);
                for (int b = 0; b < 32; ++b) d.descriptors.at<uint8_t>(i, b) = static_cast<uint8_t>(byte(rng));
            }
            auto kf = std::make_shared<KeyFrame>(d, camera, levels);
            map.addKeyFrame(kf);
            kfs.push_back(kf);
        }
        map.setFirstKeyFrame(kfs.front());
        for (int i = 0; i < points; ++i) {
            auto mp = std::make_shared<MapPoint>(map.nextMapPointId(), P[static_cast<size_t>(i)], kfs.front());
            for (auto& kf : kfs) {
                // Every keyframe sees points in its half of the cloud, so
                // covisibility weights differ.
                const auto k = static_cast<int>(kf->id() - firstId);
                if (k > 0 && (i % (k + 1)) == 0) continue;
                mp->addObservation(kf, i);
                kf->setMapPoint(i, mp);
            }
            mp->computeDistinctiveDescriptor();
            mp->updateNormalAndDepth(levels);
            map.addMapPoint(mp);
        }
        for (auto& kf : kfs) kf->updateConnections();
    }
};

}  // namespace slam::test
