#include "slam/io/synthetic_renderer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>

#include "split_mix.h"

namespace slam {

namespace {
constexpr int kRaysPerPixel = 5;  // 2x2 samples at +-0.25 px, then the centre
constexpr float kOffsets[kRaysPerPixel][2] = {
    {-0.25f, -0.25f}, {0.25f, -0.25f}, {-0.25f, 0.25f}, {0.25f, 0.25f}, {0.0f, 0.0f}};
}  // namespace

SyntheticRenderer::SyntheticRenderer(const SyntheticScene& scene, const CameraIntrinsics& camera)
    : scene_(scene), camera_(camera) {
    const size_t n =
        static_cast<size_t>(camera.width) * static_cast<size_t>(camera.height) * kRaysPerPixel;
    std::vector<cv::Point2f> px(n);
    size_t i = 0;
    for (int v = 0; v < camera.height; ++v)
        for (int u = 0; u < camera.width; ++u)
            for (const auto& o : kOffsets)
                px[i++] = {static_cast<float>(u) + o[0], static_cast<float>(v) + o[1]};
    rays_.resize(2 * n);
    const bool distorted = std::any_of(camera.distortion.begin(), camera.distortion.end(),
                                       [](double d) { return d != 0.0; });
    if (!distorted) {
        for (size_t k = 0; k < n; ++k) {
            rays_[2 * k] =
                static_cast<float>((static_cast<double>(px[k].x) - camera.cx) / camera.fx);
            rays_[2 * k + 1] =
                static_cast<float>((static_cast<double>(px[k].y) - camera.cy) / camera.fy);
        }
    } else {
        PinholeCamera cam = PinholeCamera::create(camera).value();
        std::vector<cv::Point2f> und;
        // Strong barrel distortion needs more than OpenCV's default 5 iterations.
        cv::undistortPoints(
            px, und, cam.K(), cam.distCoeffs(), cv::noArray(), cv::noArray(),
            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
        for (size_t k = 0; k < n; ++k) {
            rays_[2 * k] = und[k].x;
            rays_[2 * k + 1] = und[k].y;
        }
    }
    double widest = 0.0;
    for (size_t k = 0; k < n; ++k)
        widest = std::max(widest, static_cast<double>(rays_[2 * k] * rays_[2 * k] +
                                                      rays_[2 * k + 1] * rays_[2 * k + 1]));
    halfFov_ = std::atan(std::sqrt(widest)) + 1e-3;
}

cv::Mat SyntheticRenderer::render(const SE3& Twc, float gain, float noiseSigma,
                                  uint64_t noiseSeed) const {
    const int w = camera_.width, h = camera_.height;
    const Eigen::Matrix3d R = Twc.rotationMatrix();
    const Eigen::Vector3d o = Twc.translation();
    const float pixel = static_cast<float>(1.0 / std::min(camera_.fx, camera_.fy));
    // Only boxes in the view cone can be hit; the others cost nothing then.
    const uint64_t boxes = scene_.visibleBoxes(o, R.col(2), halfFov_);
    auto raysOf = [&](int v) {
        return rays_.data() + static_cast<size_t>(v) * static_cast<size_t>(w) * 2 * kRaysPerPixel;
    };
    auto shade = [&](const SyntheticScene::Hit& hit, const float* ray, float spacing) {
        const float range =
            static_cast<float>(hit.distance) * std::sqrt(ray[0] * ray[0] + ray[1] * ray[1] + 1.0f);
        return scene_.shade(hit, range * spacing / std::max(hit.cosine, 0.3f));
    };

    // Pass 1: the centre ray of every pixel.
    std::vector<SyntheticScene::Hit> centre(static_cast<size_t>(w) * static_cast<size_t>(h));
    std::vector<int16_t> ids(centre.size());  // surface per pixel, compact for the edge test
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            const float* ray = raysOf(v) + 8;
            SyntheticScene::Hit* out =
                centre.data() + static_cast<size_t>(v) * static_cast<size_t>(w);
            for (int u = 0; u < w; ++u, ray += 2 * kRaysPerPixel) {
                const auto hit = scene_.castRay(o, R * Eigen::Vector3d(static_cast<double>(ray[0]), static_cast<double>(ray[1]), 1.0), boxes);
                out[u] = hit ? *hit : SyntheticScene::Hit{};
                ids[static_cast<size_t>(v) * static_cast<size_t>(w) + static_cast<size_t>(u)] =
                    static_cast<int16_t>(out[u].surface);
            }
        }
    });

    // Pass 2: inside a surface the centre sample, filtered over the pixel's
    // footprint, is the pixel; where the 3x3 neighbourhood sees more than
    // one surface (silhouettes, room corners) the pixel is the mean of its
    // 2x2 samples, so geometric edges and corners are anti-aliased too.
    cv::Mat out(h, w, CV_8UC1);
    // Noise as the sum of two uniforms (triangular, variance 1/6 per unit).
    const float noiseScale = noiseSigma * std::sqrt(6.0f);
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            detail::SplitMix rng(detail::mixSeed(noiseSeed, static_cast<uint64_t>(v)));
            uint8_t* dst = out.ptr<uint8_t>(v);
            const float* ray = raysOf(v);
            const SyntheticScene::Hit* row =
                centre.data() + static_cast<size_t>(v) * static_cast<size_t>(w);
            for (int u = 0; u < w; ++u, ray += 2 * kRaysPerPixel) {
                const int id = row[u].surface;
                const int u0 = std::max(u - 1, 0), u1 = std::min(u + 1, w - 1);
                bool edge = false;
                for (int vv = std::max(v - 1, 0); vv <= std::min(v + 1, h - 1) && !edge; ++vv) {
                    const int16_t* nr =
                        ids.data() + static_cast<size_t>(vv) * static_cast<size_t>(w);
                    for (int uu = u0; uu <= u1; ++uu) edge |= nr[uu] != id;
                }
                float value = 0.0f;
                if (!edge) {
                    value = id >= 0 ? shade(row[u], ray + 8, pixel) : 0.0f;
                } else {
                    for (int s = 0; s < 4; ++s) {
                        const auto hit = scene_.castRay(
                            o, R * Eigen::Vector3d(static_cast<double>(ray[2 * s]), static_cast<double>(ray[2 * s + 1]), 1.0), boxes);
                        if (hit) value += 0.25f * shade(*hit, ray + 2 * s, 0.5f * pixel);
                    }
                }
                value *= gain;
                if (noiseSigma > 0.0f)
                    value += noiseScale * static_cast<float>(rng.uniform() + rng.uniform() - 1.0);
                dst[u] = static_cast<uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);
            }
        }
    });
    return out;
}

cv::Mat SyntheticRenderer::depth(const SE3& Twc) const {
    const int w = camera_.width, h = camera_.height;
    cv::Mat out(h, w, CV_32FC1);
    const Eigen::Matrix3d R = Twc.rotationMatrix();
    const Eigen::Vector3d o = Twc.translation();
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            float* dst = out.ptr<float>(v);
            const float* ray =
                rays_.data() + static_cast<size_t>(v) * static_cast<size_t>(w) * 2 * kRaysPerPixel;
            for (int u = 0; u < w; ++u, ray += 2 * kRaysPerPixel) {
                // The centre ray has camera z = 1, so the hit parameter is the depth.
                const auto hit = scene_.castRay(o, R * Eigen::Vector3d(static_cast<double>(ray[8]), static_cast<double>(ray[9]), 1.0));
                dst[u] = hit ? static_cast<float>(hit->distance) : 0.0f;
            }
        }
    });
    return out;
}

}  // namespace slam
