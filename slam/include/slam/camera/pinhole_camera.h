#pragma once
// Pinhole camera with radial-tangential (OpenCV k1 k2 p1 p2 [k3]) distortion.
// Keypoints are detected on the distorted image and undistorted once; all
// geometry afterwards works on undistorted pixel coordinates. Immutable after
// construction, so it is safe to share between threads.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slam {

struct CameraIntrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;
    std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3
    double fps = 20.0;
};

class PinholeCamera {
public:
    // Validates (positive focal lengths, principal point inside the image,
    // positive size and rate); the error names the offending value.
    static kpn::Result<PinholeCamera> create(const CameraIntrinsics& intrinsics);

    const CameraIntrinsics& intrinsics() const { return in_; }
    double fx() const { return in_.fx; }
    double fy() const { return in_.fy; }
    double cx() const { return in_.cx; }
    double cy() const { return in_.cy; }
    int width() const { return in_.width; }
    int height() const { return in_.height; }
    bool distorted() const;

    cv::Mat K() const;           // 3x3 CV_64F
    cv::Mat distCoeffs() const;  // 1x5 CV_64F
    Eigen::Matrix3d Keigen() const;

    // Camera-frame point to (undistorted) pixel.
    Eigen::Vector2d project(const Eigen::Vector3d& pc) const {
        return {in_.fx * pc.x() / pc.z() + in_.cx, in_.fy * pc.y() / pc.z() + in_.cy};
    }
    // Undistorted pixel to a ray with z = 1.
    Eigen::Vector3d unproject(const Eigen::Vector2d& px) const {
        return {(px.x() - in_.cx) / in_.fx, (px.y() - in_.cy) / in_.fy, 1.0};
    }

    // Distorted pixels -> undistorted pixels.
    std::vector<cv::Point2f> undistortPoints(const std::vector<cv::Point2f>& pts) const;
    // Undistorted pixels -> distorted pixels (the lens model applied; an
    // undistortPoints() round trip is exact to its iterations' tolerance).
    std::vector<cv::Point2f> distortPoints(const std::vector<cv::Point2f>& pts) const;

    // Bounds of the undistorted image (min x, max x, min y, max y), so that
    // projected points can be tested for visibility.
    const std::array<double, 4>& undistortedBounds() const { return bounds_; }
    bool inImage(const Eigen::Vector2d& px) const {
        return px.x() >= bounds_[0] && px.x() < bounds_[1] && px.y() >= bounds_[2] &&
               px.y() < bounds_[3];
    }

private:
    explicit PinholeCamera(const CameraIntrinsics& in);
    CameraIntrinsics in_;
    std::array<double, 4> bounds_{};
};

}  // namespace slam
