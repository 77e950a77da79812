// ORB extraction and matching on real frames of EuRoC MH_05 (skipped when
// the shared data folder is absent).
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "slam/camera/pinhole_camera.h"
#include "slam/feature/orb_extractor.h"
#include "slam/match/orb_matcher.h"

namespace slam {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> eurocFrames() {
    const char* env = std::getenv("KPNSLAM_DATA");
    const fs::path root =
        env ? fs::path(env) : fs::path(KPNSLAM_SOURCE_DIR) / ".." / "shared" / "data";
    const fs::path dir = root / "euroc_MH_05_difficult_seg" / "mav0" / "cam0" / "data";
    std::vector<fs::path> frames;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".png") frames.push_back(e.path());
    std::sort(frames.begin(), frames.end());
    return frames;
}

// cam0 of EuRoC (its sensor.yaml).
PinholeCamera eurocCamera() {
    CameraIntrinsics in;
    in.fx = 458.654;
    in.fy = 457.296;
    in.cx = 367.215;
    in.cy = 248.375;
    in.width = 752;
    in.height = 480;
    in.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0};
    return PinholeCamera::create(in).value();
}

std::vector<cv::KeyPoint> undistorted(const PinholeCamera& cam, std::vector<cv::KeyPoint> kps) {
    std::vector<cv::Point2f> pts;
    for (const cv::KeyPoint& kp : kps) pts.push_back(kp.pt);
    pts = cam.undistortPoints(pts);
    for (size_t i = 0; i < kps.size(); ++i) kps[i].pt = pts[i];
    return kps;
}

// The whole front end as tracking uses it: extract on the raw image,
// undistort, grid over the undistorted bounds, match; the matches must
// agree with one epipolar geometry.
TEST(OrbOnEuroc, ConsecutiveFramesMatchConsistently) {
    const std::vector<fs::path> frames = eurocFrames();
    if (frames.size() < 400) GTEST_SKIP() << "EuRoC MH_05 frames not found under KPNSLAM_DATA";
    const OrbExtractor orb(OrbParams{});
    const PinholeCamera cam = eurocCamera();
    for (size_t k : {size_t{0}, size_t{200}, size_t{390}}) {
        const cv::Mat img1 = cv::imread(frames[k].string(), cv::IMREAD_GRAYSCALE);
        const cv::Mat img2 = cv::imread(frames[k + 1].string(), cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(img1.empty()) << frames[k];
        ASSERT_FALSE(img2.empty()) << frames[k + 1];
        std::vector<cv::KeyPoint> raw1, raw2;
        cv::Mat desc1, desc2;
        orb.extract(img1, raw1, desc1);
        orb.extract(img2, raw2, desc2);
        EXPECT_EQ(raw1.size(), 1000u);
        EXPECT_EQ(raw2.size(), 1000u);
        const std::vector<cv::KeyPoint> kps1 = undistorted(cam, raw1),
                                        kps2 = undistorted(cam, raw2);
        const FeatureGrid grid2(kps2, cam.undistortedBounds());
        std::vector<cv::Point2f> prev;
        for (const cv::KeyPoint& kp : kps1) prev.push_back(kp.pt);
        std::vector<int> matches12;
        const int n = searchForInitialization(kps1, desc1, kps2, desc2, grid2, prev, matches12);
        std::vector<cv::Point2f> p1, p2;
        for (size_t i = 0; i < matches12.size(); ++i) {
            if (matches12[i] < 0) continue;
            p1.push_back(kps1[i].pt);
            p2.push_back(kps2[static_cast<size_t>(matches12[i])].pt);
        }
        ASSERT_GE(n, 80) << "frame " << k;
        // 2 px: sqrt(3.84) sigma at level 0 with sigma = 1 px, ORB-SLAM2's
        // gate; MH_05 is motion-blurred, so corners wander by about a pixel.
        std::vector<uchar> inliers;
        cv::findFundamentalMat(p1, p2, cv::FM_RANSAC, 2.0, 0.999, inliers);
        const int nInliers = cv::countNonZero(inliers);
        std::printf("frames %zu-%zu: %d initialization matches, %d RANSAC inliers (%.1f %%)\n", k,
                    k + 1, n, nInliers, 100.0 * nInliers / n);
        EXPECT_GE(nInliers, n * 85 / 100) << "frame " << k;
    }
}

}  // namespace
}  // namespace slam
