#include "slam/feature/feature_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slam {

FeatureGrid::FeatureGrid(const std::vector<cv::KeyPoint>& keypoints,
                         const std::array<double, 4>& bounds, int cols, int rows)
    : cols_(std::max(1, cols)), rows_(std::max(1, rows)) {
    minX_ = static_cast<float>(bounds[0]);
    minY_ = static_cast<float>(bounds[2]);
    // A degenerate bound would divide by zero; a tiny cell still indexes
    // correctly because of the clamping to the border cells.
    cellW_ = std::max(static_cast<float>(bounds[1] - bounds[0]), 1e-3f) / static_cast<float>(cols_);
    cellH_ = std::max(static_cast<float>(bounds[3] - bounds[2]), 1e-3f) / static_cast<float>(rows_);
    invCellW_ = 1.0f / cellW_;
    invCellH_ = 1.0f / cellH_;

    if (keypoints.size() > UINT32_MAX)
        throw std::length_error("FeatureGrid: " + std::to_string(keypoints.size()) + " keypoints, more than it indexes");
    points_.reserve(keypoints.size());
    spanMinX_ = minX_;
    spanMinY_ = minY_;
    spanMaxX_ = minX_ + cellW_ * static_cast<float>(cols_);
    spanMaxY_ = minY_ + cellH_ * static_cast<float>(rows_);
    for (const cv::KeyPoint& kp : keypoints) {
        points_.push_back({kp.pt.x, kp.pt.y, kp.octave});
        spanMinX_ = std::min(spanMinX_, kp.pt.x);
        spanMaxX_ = std::max(spanMaxX_, kp.pt.x);
        spanMinY_ = std::min(spanMinY_, kp.pt.y);
        spanMaxY_ = std::max(spanMaxY_, kp.pt.y);
    }

    // Counting sort into compressed rows: one allocation, cache friendly.
    const size_t cells = static_cast<size_t>(cols_) * static_cast<size_t>(rows_);
    cellStart_.assign(cells + 1, 0);
    std::vector<size_t> cellOfPoint(points_.size());
    for (size_t i = 0; i < points_.size(); ++i) {
        const size_t c = static_cast<size_t>(rowOf(points_[i].y) * cols_ + colOf(points_[i].x));
        cellOfPoint[i] = c;
        ++cellStart_[c + 1];
    }
    for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
    cellIndex_.resize(points_.size());
    std::vector<uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (size_t i = 0; i < points_.size(); ++i) cellIndex_[fill[cellOfPoint[i]]++] = static_cast<uint32_t>(i);
}

int FeatureGrid::colOf(float x) const {
    const float f = (x - minX_) * invCellW_;
    if (!(f >= 0.0f)) return 0;  // also catches NaN
    if (f >= static_cast<float>(cols_)) return cols_ - 1;
    return static_cast<int>(f);
}

int FeatureGrid::rowOf(float y) const {
    const float f = (y - minY_) * invCellH_;
    if (!(f >= 0.0f)) return 0;
    if (f >= static_cast<float>(rows_)) return rows_ - 1;
    return static_cast<int>(f);
}

std::array<int, 2> FeatureGrid::cellOf(float x, float y) const {
    return {colOf(x), rowOf(y)};
}

std::vector<size_t> FeatureGrid::cell(int col, int row) const {
    if (points_.empty() || col < 0 || col >= cols_ || row < 0 || row >= rows_) return {};
    const size_t c = static_cast<size_t>(row * cols_ + col);
    return {cellIndex_.begin() + static_cast<std::ptrdiff_t>(cellStart_[c]),
            cellIndex_.begin() + static_cast<std::ptrdiff_t>(cellStart_[c + 1])};
}

std::vector<size_t> FeatureGrid::featuresInArea(float x, float y, float r, int minLevel,
                                                int maxLevel) const {
    std::vector<size_t> found;
    if (points_.empty() || !(r > 0.0f)) return found;
    const int c0 = colOf(x - r), c1 = colOf(x + r);
    const int r0 = rowOf(y - r), r1 = rowOf(y + r);
    for (int row = r0; row <= r1; ++row) {
        for (int col = c0; col <= c1; ++col) {
            const size_t c = static_cast<size_t>(row * cols_ + col);
            for (size_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k) {
                const Point& p = points_[cellIndex_[k]];
                if (!levelOk(p.octave, minLevel, maxLevel)) continue;
                if (std::fabs(p.x - x) < r && std::fabs(p.y - y) < r)
                    found.push_back(cellIndex_[k]);
            }
        }
    }
    std::sort(found.begin(), found.end());
    return found;
}

std::vector<size_t> FeatureGrid::featuresNearLine(const Eigen::Vector3f& line, float maxDistance,
                                                  int minLevel, int maxLevel) const {
    std::vector<size_t> found;
    const float a = line.x(), b = line.y(), c = line.z();
    const float norm = std::hypot(a, b);
    if (points_.empty() || !(norm > 0.0f) || !(maxDistance > 0.0f)) return found;

    auto visit = [&](int col, int row) {
        const size_t cell = static_cast<size_t>(row * cols_ + col);
        for (size_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
            const Point& p = points_[cellIndex_[k]];
            if (!levelOk(p.octave, minLevel, maxLevel)) continue;
            if (std::fabs(a * p.x + b * p.y + c) < maxDistance * norm)
                found.push_back(cellIndex_[k]);
        }
    };
    // Walk along the line's dominant axis one strip of cells at a time; in
    // each strip the band around the line covers a short range of cells on
    // the other axis. The outer strips reach to the keypoints' own extent.
    // Cell assignment and strip edges are computed in float; the slack
    // (slope <= 1 along the dominant axis) covers their rounding.
    constexpr float kRoundingSlack = 0.01f;
    const bool mostlyHorizontal = std::fabs(b) >= std::fabs(a);
    const int strips = mostlyHorizontal ? cols_ : rows_;
    for (int s = 0; s < strips; ++s) {
        if (mostlyHorizontal) {
            const float xa = s == 0 ? spanMinX_ : minX_ + cellW_ * static_cast<float>(s);
            const float xb =
                s == cols_ - 1 ? spanMaxX_ : minX_ + cellW_ * static_cast<float>(s + 1);
            const float ya = -(a * xa + c) / b, yb = -(a * xb + c) / b;
            const float pad = maxDistance * norm / std::fabs(b) + kRoundingSlack;
            const int r0 = rowOf(std::min(ya, yb) - pad), r1 = rowOf(std::max(ya, yb) + pad);
            for (int row = r0; row <= r1; ++row) visit(s, row);
        } else {
            const float ya = s == 0 ? spanMinY_ : minY_ + cellH_ * static_cast<float>(s);
            const float yb =
                s == rows_ - 1 ? spanMaxY_ : minY_ + cellH_ * static_cast<float>(s + 1);
            const float xa = -(b * ya + c) / a, xb = -(b * yb + c) / a;
            const float pad = maxDistance * norm / std::fabs(a) + kRoundingSlack;
            const int c0 = colOf(std::min(xa, xb) - pad), c1 = colOf(std::max(xa, xb) + pad);
            for (int col = c0; col <= c1; ++col) visit(col, s);
        }
    }
    std::sort(found.begin(), found.end());
    return found;
}

}  // namespace slam
