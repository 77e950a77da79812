#include "synthetic_image_generator.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "slam/vocab/seeded_random.h"

namespace slam::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Scalar grey(SeededRandom& rng) { return cv::Scalar(rng.range(0, 255)); }

void drawGradient(cv::Mat& img, SeededRandom& rng) {
    const double angle = rng.uniform(0.0, 2.0 * kPi);
    const double a = rng.uniform(0.0, 255.0), b = rng.uniform(0.0, 255.0);
    const double cx = std::cos(angle), cy = std::sin(angle);
    const double span = std::abs(cx) * img.cols + std::abs(cy) * img.rows;
    const double offset = std::min(0.0, cx * img.cols) + std::min(0.0, cy * img.rows);
    for (int y = 0; y < img.rows; ++y) {
        auto* row = img.ptr<std::uint8_t>(y);
        for (int x = 0; x < img.cols; ++x) {
            const double t = (cx * x + cy * y - offset) / span;
            row[x] = cv::saturate_cast<std::uint8_t>(a + (b - a) * t);
        }
    }
}

cv::Point randomPoint(const cv::Mat& img, SeededRandom& rng) {
    return {rng.range(-img.cols / 10, img.cols + img.cols / 10),
            rng.range(-img.rows / 10, img.rows + img.rows / 10)};
}

void drawRotatedRect(cv::Mat& img, SeededRandom& rng, int scale) {
    const cv::RotatedRect r(cv::Point2f(randomPoint(img, rng)),
                            cv::Size2f(static_cast<float>(rng.range(scale / 8, scale)),
                                       static_cast<float>(rng.range(scale / 8, scale))),
                            static_cast<float>(rng.uniform(0.0, 180.0)));
    cv::Point2f corners[4];
    r.points(corners);
    std::vector<cv::Point> poly(corners, corners + 4);
    cv::fillConvexPoly(img, poly, grey(rng), rng.below(2) ? cv::LINE_AA : cv::LINE_8);
}

void drawPolygon(cv::Mat& img, SeededRandom& rng, int scale) {
    const cv::Point c = randomPoint(img, rng);
    const int n = rng.range(3, 8);
    std::vector<cv::Point> poly;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * (i + rng.uniform(0.0, 0.8)) / n;
        const double r = rng.uniform(0.2, 1.0) * scale;
        poly.emplace_back(c.x + static_cast<int>(r * std::cos(a)), c.y + static_cast<int>(r * std::sin(a)));
    }
    std::vector<std::vector<cv::Point>> polys{poly};
    cv::fillPoly(img, polys, grey(rng), cv::LINE_AA);
}

void drawEllipse(cv::Mat& img, SeededRandom& rng, int scale) {
    const cv::Size axes(rng.range(scale / 10 + 1, scale / 2), rng.range(scale / 10 + 1, scale / 2));
    const int thickness = rng.below(3) ? cv::FILLED : rng.range(1, 6);
    cv::ellipse(img, randomPoint(img, rng), axes, rng.uniform(0.0, 180.0), 0.0, 360.0, grey(rng),
                thickness, cv::LINE_AA);
}

void drawBlob(cv::Mat& img, SeededRandom& rng, int scale) {
    // A soft blob: a filled circle blurred in its own patch.
    const int r = rng.range(scale / 12 + 2, scale / 3);
    const int pad = 2 * r;
    cv::Mat patch(2 * pad, 2 * pad, CV_8U, cv::Scalar(0)), mask;
    cv::circle(patch, {pad, pad}, r, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
    cv::GaussianBlur(patch, mask, cv::Size(0, 0), r / 3.0 + 1.0);
    const cv::Point c = randomPoint(img, rng);
    const double value = rng.uniform(0.0, 255.0);
    for (int y = 0; y < mask.rows; ++y) {
        const int iy = c.y - pad + y;
        if (iy < 0 || iy >= img.rows) continue;
        for (int x = 0; x < mask.cols; ++x) {
            const int ix = c.x - pad + x;
            if (ix < 0 || ix >= img.cols) continue;
            const double a = mask.at<std::uint8_t>(y, x) / 255.0;
            auto& p = img.at<std::uint8_t>(iy, ix);
            p = cv::saturate_cast<std::uint8_t>((1.0 - a) * p + a * value);
        }
    }
}

void drawLines(cv::Mat& img, SeededRandom& rng) {
    const int n = rng.range(1, 6);
    for (int i = 0; i < n; ++i)
        cv::line(img, randomPoint(img, rng), randomPoint(img, rng), grey(rng), rng.range(1, 5),
                 cv::LINE_AA);
}

void drawCheckerboard(cv::Mat& img, SeededRandom& rng, int scale) {
    const int cell = rng.range(4, std::max(5, scale / 6));
    const int cols = rng.range(2, 7), rows = rng.range(2, 7);
    cv::Mat board(rows * cell, cols * cell, CV_8U);
    const cv::Scalar a = grey(rng), b = grey(rng);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
            board(cv::Rect(x * cell, y * cell, cell, cell)).setTo((x + y) % 2 ? a : b);
    const cv::Point c = randomPoint(img, rng);
    const double angle = rng.uniform(0.0, 360.0);
    cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(board.cols / 2.0f, board.rows / 2.0f), angle, 1.0);
    m.at<double>(0, 2) += c.x - board.cols / 2.0;
    m.at<double>(1, 2) += c.y - board.rows / 2.0;
    cv::Mat mask(board.size(), CV_8U, cv::Scalar(255)), warped, warpedMask;
    cv::warpAffine(board, warped, m, img.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpAffine(mask, warpedMask, m, img.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
    warped.copyTo(img, warpedMask);
}

void drawGlyphs(cv::Mat& img, SeededRandom& rng) {
    static const char kAlphabet[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789#%&@";
    std::string text;
    const int n = rng.range(2, 8);
    for (int i = 0; i < n; ++i) text += kAlphabet[rng.below(sizeof(kAlphabet) - 1)];
    const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX,
                         cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_PLAIN};
    cv::putText(img, text, randomPoint(img, rng), fonts[rng.below(5)], rng.uniform(0.5, 3.0),
                grey(rng), rng.range(1, 4), cv::LINE_AA);
}

void addNoise(cv::Mat& img, SeededRandom& rng) {
    // Approximately Gaussian (sum of four uniforms), sigma up to 8 grey levels.
    const double sigma = rng.uniform(0.0, 8.0);
    if (sigma < 0.5) return;
    for (int y = 0; y < img.rows; ++y) {
        auto* row = img.ptr<std::uint8_t>(y);
        for (int x = 0; x < img.cols; ++x) {
            const double u = rng.uniform() + rng.uniform() + rng.uniform() + rng.uniform() - 2.0;
            row[x] = cv::saturate_cast<std::uint8_t>(row[x] + sigma * 1.7320508 * u);
        }
    }
}

cv::Mat warp(const cv::Mat& img, SeededRandom& rng) {
    const double w = img.cols, h = img.rows;
    const cv::Point2f src[4] = {{0, 0}, {static_cast<float>(w), 0}, cv::Point2f(img.size()),
                                {0, static_cast<float>(h)}};
    cv::Point2f dst[4];
    const double jitter = 0.12;
    for (int i = 0; i < 4; ++i)
        dst[i] = src[i] + cv::Point2f(static_cast<float>(rng.uniform(-jitter, jitter) * w),
                                      static_cast<float>(rng.uniform(-jitter, jitter) * h));
    cv::Mat out;
    cv::warpPerspective(img, out, cv::getPerspectiveTransform(dst, src), img.size(), cv::INTER_LINEAR,
                        cv::BORDER_REFLECT);
    return out;
}

}  // namespace

SyntheticImageGenerator::SyntheticImageGenerator(int width, int height)
    : width_(width), height_(height) {}

cv::Mat SyntheticImageGenerator::generate(std::uint64_t seed) const {
    // Mix the seed so that consecutive seeds start unrelated streams.
    SeededRandom rng(seed * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL);
    cv::Mat img(height_, width_, CV_8U);
    if (rng.below(4) == 0)
        img.setTo(grey(rng));
    else
        drawGradient(img, rng);
    const int scale = std::max(8, std::min(width_, height_) / 2);
    const int shapes = rng.range(25, 90);
    for (int i = 0; i < shapes; ++i) {
        // Shapes shrink as they are drawn: large occluded background, fine
        // foreground detail, so features appear at every pyramid level.
        const int s = std::max(8, static_cast<int>(scale * (1.0 - 0.8 * i / shapes)));
        switch (rng.below(8)) {
            case 0: case 1: drawRotatedRect(img, rng, s); break;
            case 2: drawPolygon(img, rng, s); break;
            case 3: drawEllipse(img, rng, s); break;
            case 4: drawBlob(img, rng, s); break;
            case 5: drawLines(img, rng); break;
            case 6: drawCheckerboard(img, rng, s); break;
            default: drawGlyphs(img, rng); break;
        }
    }
    if (rng.below(3) == 0) {
        cv::Mat blurred;
        cv::GaussianBlur(img, blurred, cv::Size(0, 0), rng.uniform(0.5, 1.5));
        img = blurred;
    }
    addNoise(img, rng);
    return warp(img, rng);
}

}  // namespace slam::tools
