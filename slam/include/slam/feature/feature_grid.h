#pragma once
// Spatial index of a frame's undistorted keypoints (ORB-SLAM2's 64 x 48 cell
// grid over the undistorted image bounds), so that matching looks only at
// features near a predicted position or an epipolar line.
//
// Keypoints outside the bounds (possible at the rim of a strongly distorted
// image) are kept in the nearest border cell, so queries stay exact: an area
// query returns exactly what a brute-force scan over all keypoints would, a
// line query too up to float rounding at the very edge of the band.
// Immutable after construction; safe to query from several threads.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace slam {

class FeatureGrid {
public:
    static constexpr int kDefaultCols = 64;
    static constexpr int kDefaultRows = 48;

    // An empty grid: every query returns nothing.
    FeatureGrid() = default;
    // keypoints: undistorted; the grid copies positions and octaves, it does
    // not keep a reference. bounds: {min x, max x, min y, max y} as given by
    // PinholeCamera::undistortedBounds(). cols, rows >= 1.
    FeatureGrid(const std::vector<cv::KeyPoint>& keypoints, const std::array<double, 4>& bounds,
                int cols = kDefaultCols, int rows = kDefaultRows);

    // Indices (ascending) of the keypoints with |x - kp.x| < r and
    // |y - kp.y| < r (a square window, as ORB-SLAM2) whose octave is in
    // [minLevel, maxLevel]; a negative bound means unbounded on that side.
    std::vector<size_t> featuresInArea(float x, float y, float r, int minLevel = -1,
                                       int maxLevel = -1) const;

    // Indices (ascending) of the keypoints closer than maxDistance to the
    // line a x + b y + c = 0 (line = (a, b, c), need not be normalised), with
    // the same level filter. A degenerate line (a = b = 0) gives nothing.
    std::vector<size_t> featuresNearLine(const Eigen::Vector3f& line, float maxDistance,
                                         int minLevel = -1, int maxLevel = -1) const;

    size_t size() const { return points_.size(); }
    int cols() const { return cols_; }
    int rows() const { return rows_; }
    // Cell holding (x, y), clamped to the grid: {column, row}.
    std::array<int, 2> cellOf(float x, float y) const;
    // Keypoint indices (ascending) stored in one cell.
    std::vector<size_t> cell(int col, int row) const;

private:
    struct Point {
        float x, y;
        int octave;
    };
    int colOf(float x) const;
    int rowOf(float y) const;
    bool levelOk(int octave, int minLevel, int maxLevel) const {
        return (minLevel < 0 || octave >= minLevel) && (maxLevel < 0 || octave <= maxLevel);
    }

    int cols_ = 0, rows_ = 0;
    float minX_ = 0, minY_ = 0, invCellW_ = 0, invCellH_ = 0, cellW_ = 0, cellH_ = 0;
    // Extent of the keypoints themselves, which may exceed the bounds.
    float spanMinX_ = 0, spanMaxX_ = 0, spanMinY_ = 0, spanMaxY_ = 0;
    std::vector<Point> points_;
    // 32 bits: a keyframe keeps its grid for the map's life, and the 3073
    // offsets of the default grid took 24 KB at 64 bits.
    std::vector<uint32_t> cellStart_;  // cols * rows + 1 offsets into cellIndex_
    std::vector<uint32_t> cellIndex_;  // keypoint indices, cell by cell, ascending
};

}  // namespace slam
