#include "feature/grid_fast.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>

namespace slam {
namespace {

// cv::FAST leaves 3 px at the border of the image it is given (its Bresenham
// circle); one more pixel lets non-maximum suppression compare the outermost
// corners with their scored neighbours.
constexpr int kFastBorder = 3;
constexpr int kNmsBorder = 1;

bool rasterLess(const cv::KeyPoint& a, const cv::KeyPoint& b) {
    return a.pt.y < b.pt.y || (a.pt.y == b.pt.y && a.pt.x < b.pt.x);
}

void fastInRect(const cv::Mat& image, const cv::Rect& area, int threshold,
                std::vector<cv::KeyPoint>& out) {
    const int grow = kFastBorder + kNmsBorder;
    cv::Rect roi(area.x - grow, area.y - grow, area.width + 2 * grow, area.height + 2 * grow);
    roi &= cv::Rect(0, 0, image.cols, image.rows);
    std::vector<cv::KeyPoint> found;
    cv::FAST(image(roi), found, threshold, true);
    for (cv::KeyPoint& kp : found) {
        kp.pt.x += static_cast<float>(roi.x);
        kp.pt.y += static_cast<float>(roi.y);
        if (area.contains(cv::Point(static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y))))
            out.push_back(kp);
    }
}

}  // namespace

std::vector<cv::KeyPoint> detectGridFast(const cv::Mat& image, const GridFastParams& p) {
    std::vector<cv::KeyPoint> corners;
    const cv::Rect area(p.edge, p.edge, image.cols - 2 * p.edge, image.rows - 2 * p.edge);
    if (area.width <= 0 || area.height <= 0) return corners;

    // One pass with the initial threshold over the whole area: the same
    // corners as per-cell passes, without duplicates where cells overlap.
    fastInRect(image, area, p.iniThreshold, corners);

    const int cols =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(area.width) / p.cellSize)));
    const int rows =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(area.height) / p.cellSize)));
    const int cellW = (area.width + cols - 1) / cols;
    const int cellH = (area.height + rows - 1) / rows;
    std::vector<char> occupied(static_cast<size_t>(cols * rows), 0);
    for (const cv::KeyPoint& kp : corners) {
        const int c = (static_cast<int>(kp.pt.x) - area.x) / cellW;
        const int r = (static_cast<int>(kp.pt.y) - area.y) / cellH;
        occupied[static_cast<size_t>(r * cols + c)] = 1;
    }
    // Fallback per run of empty cells along a row: one FAST call per run
    // instead of per cell (the call overhead dominated on dark images), and
    // non-maximum suppression is not cut at the cell edges inside a run.
    const size_t strong = corners.size();
    if (!std::is_sorted(corners.begin(), corners.end(), rasterLess))
        std::sort(corners.begin(), corners.end(), rasterLess);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols;) {
            if (occupied[static_cast<size_t>(r * cols + c)]) {
                ++c;
                continue;
            }
            int end = c;
            while (end < cols && !occupied[static_cast<size_t>(r * cols + end)]) ++end;
            cv::Rect run(area.x + c * cellW, area.y + r * cellH, (end - c) * cellW, cellH);
            run &= area;
            if (!run.empty()) fastInRect(image, run, p.minThreshold, corners);
            c = end;
        }
    }
    // Raster order makes the output independent of how cells were visited.
    std::sort(corners.begin() + static_cast<std::ptrdiff_t>(strong), corners.end(), rasterLess);
    std::inplace_merge(corners.begin(), corners.begin() + static_cast<std::ptrdiff_t>(strong),
                       corners.end(), rasterLess);
    return corners;
}

}  // namespace slam
