#include "slam/camera/pinhole_camera.h"

#include <gtest/gtest.h>

namespace slam {
namespace {

CameraIntrinsics euroc() {
    CameraIntrinsics in;
    in.fx = 458.654; in.fy = 457.296; in.cx = 367.215; in.cy = 248.375;
    in.width = 752; in.height = 480;
    in.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0};
    return in;
}

TEST(PinholeCamera, RejectsInvalidCalibration) {
    CameraIntrinsics in = euroc();
    in.fx = -1;
    auto cam = PinholeCamera::create(in);
    ASSERT_FALSE(cam.ok());
    EXPECT_NE(cam.error().message.find("fx"), std::string::npos);
    in = euroc();
    in.cx = 900;
    EXPECT_FALSE(PinholeCamera::create(in).ok());
}

TEST(PinholeCamera, ProjectUnprojectRoundTrip) {
    auto cam = PinholeCamera::create(euroc());
    ASSERT_TRUE(cam.ok());
    Eigen::Vector3d p(0.3, -0.2, 2.0);
    Eigen::Vector2d px = cam->project(p);
    Eigen::Vector3d ray = cam->unproject(px);
    EXPECT_LT((ray * 2.0 - p).norm(), 1e-12);
}

TEST(PinholeCamera, UndistortInvertsDistortion) {
    auto cam = PinholeCamera::create(euroc());
    ASSERT_TRUE(cam.ok());
    // Distort a known undistorted point with the model, then undistort it.
    const auto& d = cam->intrinsics().distortion;
    double x = 0.25, y = -0.15, r2 = x * x + y * y;
    double radial = 1 + d[0] * r2 + d[1] * r2 * r2;
    double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    std::vector<cv::Point2f> pts = {{static_cast<float>(cam->fx() * xd + cam->cx()),
                                     static_cast<float>(cam->fy() * yd + cam->cy())}};
    auto u = cam->undistortPoints(pts);
    EXPECT_NEAR(u[0].x, cam->fx() * x + cam->cx(), 0.05);
    EXPECT_NEAR(u[0].y, cam->fy() * y + cam->cy(), 0.05);
    auto b = cam->undistortedBounds();
    EXPECT_LT(b[0], 0.0);  // barrel distortion widens the undistorted image
}

// distortPoints() applies the lens model (the formula above, at several
// points across the image), and undistortPoints() takes it back, up to the
// 0.12 px its 5 iterations (OpenCV's default, ORB-SLAM2's) leave near the
// corners and 0.01 px in the middle; without coefficients both are the
// identity.
TEST(PinholeCamera, DistortAppliesTheModelThatUndistortInverts) {
    auto cam = PinholeCamera::create(euroc());
    ASSERT_TRUE(cam.ok());
    const auto& d = cam->intrinsics().distortion;
    std::vector<cv::Point2f> pts, expected;
    for (double x : {-0.6, -0.25, 0.0, 0.3, 0.7})
        for (double y : {-0.45, 0.0, 0.4}) {
            const double r2 = x * x + y * y, radial = 1 + d[0] * r2 + d[1] * r2 * r2;
            const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
            const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
            pts.emplace_back(static_cast<float>(cam->fx() * x + cam->cx()), static_cast<float>(cam->fy() * y + cam->cy()));
            expected.emplace_back(static_cast<float>(cam->fx() * xd + cam->cx()),
                                  static_cast<float>(cam->fy() * yd + cam->cy()));
        }
    const auto distorted = cam->distortPoints(pts);
    ASSERT_EQ(distorted.size(), pts.size());
    const auto back = cam->undistortPoints(distorted);
    for (size_t i = 0; i < pts.size(); ++i) {
        EXPECT_NEAR(distorted[i].x, expected[i].x, 1e-3) << i;
        EXPECT_NEAR(distorted[i].y, expected[i].y, 1e-3) << i;
        const double within = cv::norm(pts[i] - cv::Point2f(static_cast<float>(cam->cx()), static_cast<float>(cam->cy()))) <
                                      0.3 * cam->fx()
                                  ? 0.01
                                  : 0.15;
        EXPECT_NEAR(back[i].x, pts[i].x, within) << i;
        EXPECT_NEAR(back[i].y, pts[i].y, within) << i;
    }
    CameraIntrinsics plain = euroc();
    plain.distortion = {0, 0, 0, 0, 0};
    auto pinhole = PinholeCamera::create(plain);
    ASSERT_TRUE(pinhole.ok());
    const auto same = pinhole->distortPoints(pts);
    for (size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(same[i], pts[i]);
}

}  // namespace
}  // namespace slam
