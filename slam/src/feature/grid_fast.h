#pragma once
// FAST corners of one pyramid level, ORB-SLAM2 style: the detection area is
// cut into cells of about 30 px; corners found with the initial threshold are
// kept, and only cells where that finds nothing are searched again with the
// minimum threshold, so that weakly textured parts of the image still get
// corners without flooding the textured parts with weak ones.

#include <vector>

#include <opencv2/core.hpp>

namespace slam {

struct GridFastParams {
    int edge = 16;  // corners lie in [edge, size - edge) on both axes
    int cellSize = 30;
    int iniThreshold = 20;
    int minThreshold = 7;
};

// image: CV_8UC1. Returns corners (level coordinates, integer positions,
// response = FAST score, non-maximum suppressed) in raster order (y, then x).
// Reentrant.
std::vector<cv::KeyPoint> detectGridFast(const cv::Mat& image, const GridFastParams& params);

}  // namespace slam
