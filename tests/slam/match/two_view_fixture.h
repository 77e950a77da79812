#pragma once
// Two views of one procedural texture related by a known homography, with
// ORB features extracted from both: ground truth for every matcher.

#include <cmath>

#include <opencv2/core.hpp>

#include "../feature/synthetic_texture.h"
#include "slam/feature/feature_grid.h"
#include "slam/feature/orb_extractor.h"

namespace slam::test {

struct TwoViews {
    cv::Mat H;  // 3x3 CV_64F, view 1 pixel -> view 2 pixel
    std::vector<cv::KeyPoint> kps1, kps2;
    cv::Mat desc1, desc2;
    FeatureGrid grid2;

    // Correct when view-1 feature i1 lands within tolerance * its level's
    // scale of view-2 feature i2.
    bool correct(size_t i1, size_t i2, float tolerance = 2.5f) const {
        const cv::Point2f p = apply(H, kps1[i1].pt);
        const float s = std::max(kps1[i1].size, kps2[i2].size) / 31.0f;
        return cv::norm(p - kps2[i2].pt) < static_cast<double>(tolerance * s);
    }
};

// H = T(center + shift) * R(angleDeg) * S(scale) * T(-center), plus a small
// projective term: a camera turning and moving in front of a plane.
inline cv::Mat similarity(double angleDeg, double scale, cv::Point2d shift, double projective) {
    const double a = angleDeg * CV_PI / 180.0, c = std::cos(a) * scale, s = std::sin(a) * scale;
    const double cx = 376, cy = 240;
    cv::Mat H = (cv::Mat_<double>(3, 3) << c, -s, cx + shift.x - c * cx + s * cy,  //
                 s, c, cy + shift.y - s * cx - c * cy,                             //
                 projective, 0, 1);
    return H;
}

inline TwoViews makeTwoViews(const OrbExtractor& orb, const cv::Mat& H, uint64_t seed) {
    TwoViews v;
    v.H = H;
    const cv::Size size(752, 480);
    const cv::Mat img1 = makeTexture(size, seed);
    const cv::Mat img2 = warp(img1, H, size);
    orb.extract(img1, v.kps1, v.desc1);
    orb.extract(img2, v.kps2, v.desc2);
    v.grid2 = FeatureGrid(v.kps2, {0.0, 752.0, 0.0, 480.0});
    return v;
}

}  // namespace slam::test
