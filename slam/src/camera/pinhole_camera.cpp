#include "slam/camera/pinhole_camera.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

namespace slam {
namespace {

constexpr int kUndistortIterations = 5;

}  // namespace

kpn::Result<PinholeCamera> PinholeCamera::create(const CameraIntrinsics& in) {
    auto bad = [](const std::string& what) { return kpn::Error("invalid calibration: " + what); };
    if (!(in.fx > 0) || !std::isfinite(in.fx)) return bad("fx must be > 0, got " + std::to_string(in.fx));
    if (!(in.fy > 0) || !std::isfinite(in.fy)) return bad("fy must be > 0, got " + std::to_string(in.fy));
    if (in.width <= 0 || in.height <= 0)
        return bad("image size must be positive, got " + std::to_string(in.width) + "x" +
                   std::to_string(in.height));
    if (!(in.cx > 0 && in.cx < in.width)) return bad("cx must lie inside the image width, got " + std::to_string(in.cx));
    if (!(in.cy > 0 && in.cy < in.height)) return bad("cy must lie inside the image height, got " + std::to_string(in.cy));
    if (!(in.fps > 0) || !std::isfinite(in.fps)) return bad("fps must be > 0, got " + std::to_string(in.fps));
    for (double d : in.distortion)
        if (!std::isfinite(d)) return bad("distortion coefficients must be finite");
    return PinholeCamera(in);
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& in) : in_(in) {
    if (!distorted()) {
        bounds_ = {0.0, static_cast<double>(in.width), 0.0, static_cast<double>(in.height)};
        return;
    }
    const float w = static_cast<float>(in.width), h = static_cast<float>(in.height);
    std::vector<cv::Point2f> corners = {{0, 0}, {w, 0}, {0, h}, {w, h}};
    auto u = undistortPoints(corners);
    bounds_ = {static_cast<double>(std::min(u[0].x, u[2].x)), static_cast<double>(std::max(u[1].x, u[3].x)),
               static_cast<double>(std::min(u[0].y, u[1].y)), static_cast<double>(std::max(u[2].y, u[3].y))};
}

bool PinholeCamera::distorted() const {
    return std::any_of(in_.distortion.begin(), in_.distortion.end(), [](double d) { return d != 0.0; });
}

cv::Mat PinholeCamera::K() const {
    cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
    K.at<double>(0, 0) = in_.fx;
    K.at<double>(1, 1) = in_.fy;
    K.at<double>(0, 2) = in_.cx;
    K.at<double>(1, 2) = in_.cy;
    return K;
}

cv::Mat PinholeCamera::distCoeffs() const {
    cv::Mat D(1, 5, CV_64F);
    for (int i = 0; i < 5; ++i) D.at<double>(0, i) = in_.distortion[static_cast<size_t>(i)];
    return D;
}

Eigen::Matrix3d PinholeCamera::Keigen() const {
    Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
    K(0, 0) = in_.fx;
    K(1, 1) = in_.fy;
    K(0, 2) = in_.cx;
    K(1, 2) = in_.cy;
    return K;
}

std::vector<cv::Point2f> PinholeCamera::undistortPoints(const std::vector<cv::Point2f>& pts) const {
    if (!distorted() || pts.empty()) return pts;
    std::vector<cv::Point2f> out;
    cv::Mat Km = K();
    // OpenCV's default, spelled out (and what ORB-SLAM2 uses): 5 fixed-point
    // iterations, which stop short of the model by up to 0.12 px near the
    // corners of a EuRoC image. Iterated to convergence (50 iterations, as
    // the synthetic renderer draws the lens), the distorted synthetic room
    // is tracked far better (room_short?distort=1 ATE 0.0073 -> 0.0025 m)
    // but the EuRoC MH05 segment worse on all 8 RANSAC seeds measured (mean
    // 0.0300 -> 0.0385 m; seeds 0-3 at 10 iterations 0.0349, at 3 0.083).
    // A smaller or larger k1 does not account for it: converged, k1 x 0.97 /
    // 0.99 / 1.01 give 0.145 / 0.0389 / 0.084 m (seeds 0-3). Why the
    // truncated inverse suits this sequence is not known (docs/accuracy.md).
    cv::undistortPoints(pts, out, Km, distCoeffs(), cv::noArray(), Km,
                        cv::TermCriteria(cv::TermCriteria::COUNT, kUndistortIterations, 0.01));
    return out;
}

std::vector<cv::Point2f> PinholeCamera::distortPoints(const std::vector<cv::Point2f>& pts) const {
    if (!distorted() || pts.empty()) return pts;
    std::vector<cv::Point3d> rays;
    rays.reserve(pts.size());
    for (const auto& p : pts) {
        const Eigen::Vector3d r = unproject({static_cast<double>(p.x), static_cast<double>(p.y)});
        rays.emplace_back(r.x(), r.y(), 1.0);
    }
    std::vector<cv::Point2d> projected;
    const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
    cv::projectPoints(rays, zero, zero, K(), distCoeffs(), projected);
    std::vector<cv::Point2f> out;
    out.reserve(projected.size());
    for (const auto& p : projected) out.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    return out;
}

}  // namespace slam
