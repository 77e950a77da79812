#include "procedural_texture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "split_mix.h"

namespace slam::detail {

namespace {

// Smooth noise: a coarse random grid of `cell` texels, bicubically enlarged.
void addSmoothNoise(cv::Mat& img, double cellTexels, double amplitude, SplitMix& rng) {
    const int gw = std::max(2, static_cast<int>(std::ceil(img.cols / cellTexels)) + 1);
    const int gh = std::max(2, static_cast<int>(std::ceil(img.rows / cellTexels)) + 1);
    cv::Mat grid(gh, gw, CV_32F);
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x)
            grid.at<float>(y, x) = static_cast<float>(rng.uniform(-amplitude, amplitude));
    cv::Mat big;
    cv::resize(grid, big, img.size(), 0, 0, cv::INTER_CUBIC);
    img += big;
}

// Contrasting gray: half the shapes are clearly dark or bright, so that
// their corners pass FAST's threshold against most backgrounds.
double gray(SplitMix& rng) {
    const double u = rng.uniform();
    if (u < 0.25) return rng.uniform(5, 60);
    if (u < 0.5) return rng.uniform(195, 250);
    return rng.uniform(20, 235);
}

void paintShapes(cv::Mat& img, double texel, SplitMix& rng) {
    const double area = img.cols * texel * img.rows * texel;
    auto px = [texel](double metres) { return metres / texel; };
    auto count = [&](double perSquareMetre) {
        return static_cast<int>(std::lround(area * perSquareMetre));
    };
    auto randomRect = [&](double minM, double maxM, bool rotated) {
        const double w = px(rng.uniform(minM, maxM)), h = px(rng.uniform(minM, maxM));
        const double cx = rng.uniform(0, img.cols), cy = rng.uniform(0, img.rows);
        const double level = gray(rng);
        if (!rotated) {
            cv::rectangle(img,
                          cv::Point(static_cast<int>(cx - w / 2), static_cast<int>(cy - h / 2)),
                          cv::Point(static_cast<int>(cx + w / 2), static_cast<int>(cy + h / 2)),
                          cv::Scalar(level), cv::FILLED);
            return;
        }
        const cv::RotatedRect rr(cv::Point2f(static_cast<float>(cx), static_cast<float>(cy)),
                                 cv::Size2f(static_cast<float>(w), static_cast<float>(h)),
                                 static_cast<float>(rng.uniform(0, 180)));
        cv::Point2f c[4];
        rr.points(c);
        std::vector<cv::Point> pts;
        for (const auto& p : c)
            pts.emplace_back(static_cast<int>(std::lround(p.x)),
                             static_cast<int>(std::lround(p.y)));
        cv::fillConvexPoly(img, pts, cv::Scalar(level), cv::LINE_AA);
    };
    // Large to small, so small detail stays visible on top.
    for (int i = count(6); i > 0; --i) randomRect(0.25, 0.6, rng.uniform() < 0.3);
    for (int i = count(15); i > 0; --i) randomRect(0.08, 0.25, rng.uniform() < 0.3);
    for (int i = count(18); i > 0; --i) {
        const cv::Point c(rng.integer(0, img.cols), rng.integer(0, img.rows));
        const cv::Size axes(static_cast<int>(px(rng.uniform(0.02, 0.1))),
                            static_cast<int>(px(rng.uniform(0.02, 0.1))));
        cv::ellipse(img, c, axes, rng.uniform(0, 180), 0, 360, cv::Scalar(gray(rng)), cv::FILLED,
                    cv::LINE_AA);
    }
    for (int i = count(3); i > 0; --i) {
        const int n = rng.integer(3, 6);
        const double s = px(rng.uniform(0.02, 0.05));
        const double x0 = rng.uniform(0, img.cols), y0 = rng.uniform(0, img.rows);
        const double a = gray(rng), b = 255.0 - a;
        for (int yy = 0; yy < n; ++yy)
            for (int xx = 0; xx < n; ++xx)
                cv::rectangle(
                    img, cv::Point(static_cast<int>(x0 + xx * s), static_cast<int>(y0 + yy * s)),
                    cv::Point(static_cast<int>(x0 + (xx + 1) * s) - 1,
                              static_cast<int>(y0 + (yy + 1) * s) - 1),
                    cv::Scalar((xx + yy) % 2 ? a : b), cv::FILLED);
    }
    for (int i = count(45); i > 0; --i) randomRect(0.015, 0.08, rng.uniform() < 0.2);
}

}  // namespace

ProceduralTexture ProceduralTexture::paint(double widthM, double heightM, double texel,
                                           uint64_t seed) {
    SplitMix rng(seed);
    const int w = std::max(8, static_cast<int>(std::ceil(widthM / texel)));
    const int h = std::max(8, static_cast<int>(std::ceil(heightM / texel)));
    cv::Mat base(h, w, CV_32F, cv::Scalar(rng.uniform(90, 160)));
    addSmoothNoise(base, 0.5 / texel, 45.0, rng);
    addSmoothNoise(base, 0.05 / texel, 15.0, rng);
    cv::Mat img;
    base.convertTo(img, CV_8U);
    paintShapes(img, texel, rng);
    cv::GaussianBlur(img, img, cv::Size(3, 3), 0.6);  // soften the drawn steps to about a texel

    ProceduralTexture t;
    t.texel_ = texel;
    t.invTexel_ = static_cast<float>(1.0 / texel);
    t.levels_.push_back(img);
    while (t.levels_.back().cols >= 16 && t.levels_.back().rows >= 16) {
        cv::Mat down;
        cv::pyrDown(t.levels_.back(), down);
        t.levels_.push_back(down);
    }
    for (const cv::Mat& l : t.levels_)
        t.scales_.push_back(static_cast<float>(l.cols / (static_cast<double>(w) * texel)));
    return t;
}

float ProceduralTexture::bilinear(size_t level, float x, float y) const {
    const cv::Mat& img = levels_[level];
    x = std::clamp(x, 0.0f, static_cast<float>(img.cols - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(img.rows - 1));
    const int x0 = std::min(static_cast<int>(x), img.cols - 2);
    const int y0 = std::min(static_cast<int>(y), img.rows - 2);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const uint8_t* r0 = img.ptr<uint8_t>(y0) + x0;
    const uint8_t* r1 = r0 + img.step[0];
    const float top = static_cast<float>(r0[0]) + fx * static_cast<float>(r0[1] - r0[0]);
    const float bottom = static_cast<float>(r1[0]) + fx * static_cast<float>(r1[1] - r1[0]);
    return top + fy * (bottom - top);
}

float ProceduralTexture::sample(float u, float v, float footprint) const {
    // Texel centres sit at (i + 0.5) texels; level L has texels 2^L larger.
    const float lod = std::log2(std::max(footprint * invTexel_, 1.0f));
    const size_t maxLevel = levels_.size() - 1;
    size_t l0 = static_cast<size_t>(lod);
    if (l0 >= maxLevel) {
        const float s = scales_[maxLevel];
        return bilinear(maxLevel, u * s - 0.5f, v * s - 0.5f);
    }
    const float frac = lod - static_cast<float>(l0);
    const float s0 = scales_[l0], s1 = scales_[l0 + 1];
    const float a = bilinear(l0, u * s0 - 0.5f, v * s0 - 0.5f);
    if (frac < 1e-3f) return a;
    const float b = bilinear(l0 + 1, u * s1 - 0.5f, v * s1 - 0.5f);
    return a + frac * (b - a);
}

}  // namespace slam::detail
