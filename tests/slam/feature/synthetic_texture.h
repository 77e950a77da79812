#pragma once
// Procedural, deterministic test images for the feature and match tests:
// random filled rectangles and ellipses, blurred, with mild noise. Corners
// everywhere, no two regions alike, nothing read from disk.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace slam::test {

inline cv::Mat makeTexture(cv::Size size, uint64_t seed, int shapes = 900, double noise = 2.0) {
    cv::RNG rng(seed);
    cv::Mat img(size, CV_8UC1, cv::Scalar(128));
    for (int i = 0; i < shapes; ++i) {
        const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
        const int w = rng.uniform(4, 40), h = rng.uniform(4, 40);
        const cv::Scalar gray(rng.uniform(0, 256));
        if (rng.uniform(0, 2) == 0) {
            cv::rectangle(img, cv::Rect(c.x - w / 2, c.y - h / 2, w, h), gray, cv::FILLED);
        } else {
            cv::ellipse(img, c, cv::Size(w / 2, h / 2), rng.uniform(0.0, 180.0), 0, 360, gray,
                        cv::FILLED, cv::LINE_AA);
        }
    }
    cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
    if (noise > 0) {
        cv::Mat n(size, CV_16SC1);
        rng.fill(n, cv::RNG::NORMAL, 0, noise);
        cv::Mat sum;
        img.convertTo(sum, CV_16SC1);
        sum += n;
        sum.convertTo(img, CV_8UC1);
    }
    return img;
}

// Same image warped by a 2x3 affine or 3x3 homography (linear, replicated
// border: the border region is excluded from comparisons anyway).
inline cv::Mat warp(const cv::Mat& img, const cv::Mat& H, cv::Size size) {
    cv::Mat out;
    if (H.rows == 2) {
        cv::warpAffine(img, out, H, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    } else {
        cv::warpPerspective(img, out, H, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    }
    return out;
}

inline cv::Point2f apply(const cv::Mat& H, const cv::Point2f& p) {
    const double x = p.x, y = p.y;
    if (H.rows == 2) {
        return {static_cast<float>(H.at<double>(0, 0) * x + H.at<double>(0, 1) * y +
                                   H.at<double>(0, 2)),
                static_cast<float>(H.at<double>(1, 0) * x + H.at<double>(1, 1) * y +
                                   H.at<double>(1, 2))};
    }
    const double w = H.at<double>(2, 0) * x + H.at<double>(2, 1) * y + H.at<double>(2, 2);
    return {static_cast<float>(
                (H.at<double>(0, 0) * x + H.at<double>(0, 1) * y + H.at<double>(0, 2)) / w),
            static_cast<float>(
                (H.at<double>(1, 0) * x + H.at<double>(1, 1) * y + H.at<double>(1, 2)) / w)};
}

}  // namespace slam::test
