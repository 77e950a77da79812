#pragma once
// Top-down plot of an estimated (already aligned) trajectory against ground
// truth, drawn with OpenCV: equal-aspect axes with metre ticks and grid, a
// scale bar, a legend and start markers. Pure functions.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slam {

struct TrajectoryPlotOptions {
    int width = 900, height = 800;  // pixels
    std::string title;
    // World axes shown horizontally and vertically; -1 picks the two along
    // which the ground truth spreads most (x-y for EuRoC, x-z for KITTI).
    int horizontalAxis = -1, verticalAxis = -1;
};

// CV_8UC3 image. Either list may be empty (not both).
cv::Mat drawTrajectoryPlot(const std::vector<Eigen::Vector3d>& groundTruth,
                           const std::vector<Eigen::Vector3d>& estimate,
                           const TrajectoryPlotOptions& options = {});

kpn::Status writeTrajectoryPlot(const std::string& pngPath,
                                const std::vector<Eigen::Vector3d>& groundTruth,
                                const std::vector<Eigen::Vector3d>& estimate,
                                const TrajectoryPlotOptions& options = {});

}  // namespace slam
