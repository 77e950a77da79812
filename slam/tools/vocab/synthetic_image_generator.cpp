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

cv::Scalar grey(SeededRandom& rng) {
    return cv::Scalar(rng.range(0, 255));
}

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

void drawRotatedRect(cv::Mat& img, SeededRandom& rng, int scale, const cv::Scalar& colour) {
    const cv::RotatedRect r(cv::Point2f(randomPoint(img, rng)),
                            cv::Size2f(static_cast<float>(rng.range(scale / 8, scale)),
                                       static_cast<float>(rng.range(scale / 8, scale))),
                            static_cast<float>(rng.uniform(0.0, 180.0)));
    cv::Point2f corners[4];
    r.points(corners);
    std::vector<cv::Point> poly(corners, corners + 4);
    cv::fillConvexPoly(img, poly, colour, rng.below(2) ? cv::LINE_AA : cv::LINE_8);
}

void drawPolygon(cv::Mat& img, SeededRandom& rng, int scale, const cv::Scalar& colour) {
    const cv::Point c = randomPoint(img, rng);
    const int n = rng.range(3, 8);
    std::vector<cv::Point> poly;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * (i + rng.uniform(0.0, 0.8)) / n;
        const double r = rng.uniform(0.2, 1.0) * scale;
        poly.emplace_back(c.x + static_cast<int>(r * std::cos(a)),
                          c.y + static_cast<int>(r * std::sin(a)));
    }
    std::vector<std::vector<cv::Point>> polys{poly};
    cv::fillPoly(img, polys, colour, cv::LINE_AA);
}

void drawEllipse(cv::Mat& img, SeededRandom& rng, int scale, const cv::Scalar& colour) {
    const cv::Size axes(rng.range(scale / 10 + 1, scale / 2), rng.range(scale / 10 + 1, scale / 2));
    const int thickness = rng.below(3) ? cv::FILLED : rng.range(1, 6);
    cv::ellipse(img, randomPoint(img, rng), axes, rng.uniform(0.0, 180.0), 0.0, 360.0, colour,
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

void drawLines(cv::Mat& img, SeededRandom& rng, const cv::Scalar& colour) {
    const int n = rng.range(1, 6);
    for (int i = 0; i < n; ++i)
        cv::line(img, randomPoint(img, rng), randomPoint(img, rng), colour, rng.range(1, 5),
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
    cv::Mat m =
        cv::getRotationMatrix2D(cv::Point2f(board.cols / 2.0f, board.rows / 2.0f), angle, 1.0);
    m.at<double>(0, 2) += c.x - board.cols / 2.0;
    m.at<double>(1, 2) += c.y - board.rows / 2.0;
    cv::Mat mask(board.size(), CV_8U, cv::Scalar(255)), warped, warpedMask;
    cv::warpAffine(board, warped, m, img.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpAffine(mask, warpedMask, m, img.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
    warped.copyTo(img, warpedMask);
}

void drawGlyphs(cv::Mat& img, SeededRandom& rng, const cv::Scalar& colour) {
    static const char kAlphabet[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789#%&@";
    std::string text;
    const int n = rng.range(2, 8);
    for (int i = 0; i < n; ++i) text += kAlphabet[rng.below(sizeof(kAlphabet) - 1)];
    const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                         cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX,
                         cv::FONT_HERSHEY_PLAIN};
    cv::putText(img, text, randomPoint(img, rng), fonts[rng.below(5)], rng.uniform(0.5, 3.0),
                colour, rng.range(1, 4), cv::LINE_AA);
}

// Fractal value noise in [0, 1]: random grids from coarse to fine, each
// upsampled and added with a falling amplitude, like the 1/f spectrum of
// natural texture (bark, gravel, concrete) that flat shapes lack.
cv::Mat fractalNoise(cv::Size size, SeededRandom& rng) {
    cv::Mat sum(size, CV_32F, cv::Scalar(0)), grid, up;
    const double persistence = rng.uniform(0.45, 0.8);
    double amplitude = 1.0, total = 0.0;
    for (int cells = rng.range(2, 6); cells < std::max(size.width, size.height) / 2; cells *= 2) {
        const int gw = cells, gh = std::max(2, cells * size.height / size.width);
        grid.create(gh, gw, CV_32F);
        for (int y = 0; y < gh; ++y)
            for (int x = 0; x < gw; ++x) grid.at<float>(y, x) = static_cast<float>(rng.uniform());
        cv::resize(grid, up, size, 0, 0, cv::INTER_CUBIC);
        sum += up * amplitude;
        total += amplitude;
        amplitude *= persistence;
    }
    return sum / total;
}

// A texture as 8-bit grey with a random contrast and mean.
cv::Mat texture(cv::Size size, SeededRandom& rng) {
    const cv::Mat n = fractalNoise(size, rng);
    const double contrast = rng.uniform(80.0, 500.0), mean = rng.uniform(30.0, 225.0);
    cv::Mat out;
    n.convertTo(out, CV_8U, contrast, mean - 0.5 * contrast);
    return out;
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
    const cv::Point2f src[4] = {
        {0, 0}, {static_cast<float>(w), 0}, cv::Point2f(img.size()), {0, static_cast<float>(h)}};
    cv::Point2f dst[4];
    const double jitter = 0.12;
    for (int i = 0; i < 4; ++i)
        dst[i] = src[i] + cv::Point2f(static_cast<float>(rng.uniform(-jitter, jitter) * w),
                                      static_cast<float>(rng.uniform(-jitter, jitter) * h));
    cv::Mat out;
    cv::warpPerspective(img, out, cv::getPerspectiveTransform(dst, src), img.size(),
                        cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return out;
}

}  // namespace

SyntheticImageGenerator::SyntheticImageGenerator(int width, int height)
    : width_(width), height_(height) {}

cv::Mat SyntheticImageGenerator::generate(std::uint64_t seed) const {
    SeededRandom rng(seed);
    cv::Mat img(height_, width_, CV_8U);
    switch (rng.below(3)) {
        case 0:
            img.setTo(grey(rng));
            break;
        case 1:
            drawGradient(img, rng);
            break;
        default:
            img = texture(img.size(), rng);
            break;
    }
    // A few textures per image; textured shapes take one with their own
    // contrast, so regions differ in texture and not only in grey level.
    std::vector<cv::Mat> textures;
    for (int i = 0; i < 3; ++i) textures.push_back(fractalNoise(img.size(), rng));
    const int scale = std::max(8, std::min(width_, height_) / 2);
    const int shapes = rng.range(25, 90);
    cv::Mat mask(img.size(), CV_8U), fill;
    for (int i = 0; i < shapes; ++i) {
        // Shapes shrink as they are drawn: large occluded background, fine
        // foreground detail, so features appear at every pyramid level.
        const int s = std::max(8, static_cast<int>(scale * (1.0 - 0.8 * i / shapes)));
        const auto kind = rng.below(8);
        if (kind == 4) {
            drawBlob(img, rng, s);
            continue;
        }
        if (kind == 6) {
            drawCheckerboard(img, rng, s);
            continue;
        }
        const bool textured = rng.below(5) < 2;
        cv::Mat& canvas = textured ? mask : img;
        const cv::Scalar colour = textured ? cv::Scalar(255) : grey(rng);
        if (textured) mask.setTo(0);
        switch (kind) {
            case 0:
            case 1:
                drawRotatedRect(canvas, rng, s, colour);
                break;
            case 2:
                drawPolygon(canvas, rng, s, colour);
                break;
            case 3:
                drawEllipse(canvas, rng, s, colour);
                break;
            case 5:
                drawLines(canvas, rng, colour);
                break;
            default:
                drawGlyphs(canvas, rng, colour);
                break;
        }
        if (textured) {
            const double contrast = rng.uniform(80.0, 500.0), mean = rng.uniform(30.0, 225.0);
            textures[rng.below(textures.size())].convertTo(fill, CV_8U, contrast,
                                                           mean - 0.5 * contrast);
            fill.copyTo(img, mask);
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
