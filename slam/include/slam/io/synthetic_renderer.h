#pragma once
// Renders a SyntheticScene through a pinhole camera by ray casting. Texture
// is looked up trilinearly from mip levels chosen by each sample's footprint,
// so far or slanted texture does not alias. Pixels whose neighbourhood sees
// more than one surface (silhouettes, room corners) are 2x2 supersampled so
// geometric edges are clean; elsewhere one centre ray filtered over the
// pixel's footprint gives the same result at a quarter of the cost. With distortion
// coefficients in the intrinsics the image is the distorted one (each sample
// ray comes from undistorting its pixel position). Rows are rendered in
// parallel; every pixel depends only on its own rays, so the output is
// bit-identical whatever the thread count. Borrows the scene, which must
// outlive it. Safe to call from several threads.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/camera/pinhole_camera.h"
#include "slam/geometry/se3.h"
#include "slam/io/synthetic_scene.h"

namespace slam {

class SyntheticRenderer {
public:
    SyntheticRenderer(const SyntheticScene& scene, const CameraIntrinsics& camera);

    // CV_8UC1 view from camera pose Twc; intensities scaled by gain, plus
    // zero-mean noise of `noiseSigma` gray levels drawn from noiseSeed.
    cv::Mat render(const SE3& Twc, float gain = 1.0f, float noiseSigma = 0.0f,
                   uint64_t noiseSeed = 0) const;
    // CV_32FC1 depth (camera z, metres) along each pixel's centre ray.
    cv::Mat depth(const SE3& Twc) const;

    const CameraIntrinsics& camera() const { return camera_; }

private:
    const SyntheticScene& scene_;
    CameraIntrinsics camera_;
    // Undistorted normalised (x, y) of each sample: per pixel 4 samples, then
    // the pixel centre; 10 floats per pixel, row-major.
    std::vector<float> rays_;
    double halfFov_ = 0.0;  // widest angle of any ray from the optical axis
};

}  // namespace slam
