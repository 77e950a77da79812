#include "feature/orb_descriptor.h"

#include <cmath>
#include <numbers>

#include <opencv2/core/hal/intrin.hpp>

namespace slam {

OrbDescriptor::OrbDescriptor() : pattern_(orbSamplingPattern()) {
    for (int v = 0; v <= kHalfPatch; ++v) {
        int u = 0;
        while ((u + 1) * (u + 1) + v * v <= kHalfPatch * kHalfPatch) ++u;
        umax_[static_cast<size_t>(v)] = u;
    }
    for (size_t i = 0; i < pattern_.size(); ++i) {
        px_[2 * i] = pattern_[i].x1;
        py_[2 * i] = pattern_[i].y1;
        px_[2 * i + 1] = pattern_[i].x2;
        py_[2 * i + 1] = pattern_[i].y2;
    }
}

float OrbDescriptor::orientation(const cv::Mat& image, int x, int y) const {
    const uint8_t* center = image.ptr<uint8_t>(y) + x;
    const int step = static_cast<int>(image.step1());
    int m10 = 0, m01 = 0;
    for (int u = -kHalfPatch; u <= kHalfPatch; ++u) m10 += u * center[u];
    // Rows v and -v share the same half-width, so one pass covers both.
    for (int v = 1; v <= kHalfPatch; ++v) {
        int vSum = 0;
        const int d = umax_[static_cast<size_t>(v)];
        for (int u = -d; u <= d; ++u) {
            const int below = center[u + v * step], above = center[u - v * step];
            vSum += below - above;
            m10 += u * (below + above);
        }
        m01 += v * vSum;
    }
    float angle = std::atan2(static_cast<float>(m01), static_cast<float>(m10)) *
                  (180.0f / std::numbers::pi_v<float>);
    if (angle < 0.0f) angle += 360.0f;
    if (angle >= 360.0f) angle -= 360.0f;  // -0 rounding can give exactly 360
    return angle;
}

void OrbDescriptor::describe(const cv::Mat& blurred, int x, int y, float angleDeg,
                             uint8_t* out) const {
    const float rad = angleDeg * (std::numbers::pi_v<float> / 180.0f);
    const float c = std::cos(rad), s = std::sin(rad);
    const uint8_t* center = blurred.ptr<uint8_t>(y) + x;
    const int step = static_cast<int>(blurred.step1());

    // Pixel offsets of the rotated points, rounded to nearest (ties to even,
    // as cvRound), without fused multiply-adds so that the vector and scalar
    // paths agree bit for bit.
    alignas(16) std::array<int, 2 * kOrbTests> offset;
    size_t i = 0;
#if CV_SIMD128
    const cv::v_float32x4 vc = cv::v_setall_f32(c), vs = cv::v_setall_f32(s);
    const cv::v_int32x4 vstep = cv::v_setall_s32(step);
    for (; i + 4 <= offset.size(); i += 4) {
        const cv::v_float32x4 px = cv::v_load_aligned(px_.data() + i);
        const cv::v_float32x4 py = cv::v_load_aligned(py_.data() + i);
        const cv::v_int32x4 rx = cv::v_round(px * vc - py * vs);
        const cv::v_int32x4 ry = cv::v_round(px * vs + py * vc);
        cv::v_store_aligned(offset.data() + i, ry * vstep + rx);
    }
#endif
    for (; i < offset.size(); ++i) {
        const float rx = px_[i] * c - py_[i] * s, ry = px_[i] * s + py_[i] * c;
        offset[i] = cvRound(ry) * step + cvRound(rx);
    }

    for (size_t byte = 0; byte < kOrbTests / 8; ++byte) {
        uint8_t value = 0;
        for (size_t bit = 0; bit < 8; ++bit) {
            const size_t t = 2 * (byte * 8 + bit);
            value |= static_cast<uint8_t>((center[offset[t]] < center[offset[t + 1]]) << bit);
        }
        out[byte] = value;
    }
}

}  // namespace slam
