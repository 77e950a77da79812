#include "feature/orb_descriptor.h"

#include <cmath>
#include <numbers>

namespace slam {

OrbDescriptor::OrbDescriptor() : pattern_(orbSamplingPattern()) {
    for (int v = 0; v <= kHalfPatch; ++v) {
        int u = 0;
        while ((u + 1) * (u + 1) + v * v <= kHalfPatch * kHalfPatch) ++u;
        umax_[static_cast<size_t>(v)] = u;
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
    auto sample = [&](int px, int py) {
        const float fx = static_cast<float>(px), fy = static_cast<float>(py);
        const int rx = cvRound(fx * c - fy * s);
        const int ry = cvRound(fx * s + fy * c);
        return center[ry * step + rx];
    };
    for (int byte = 0; byte < kOrbTests / 8; ++byte) {
        uint8_t value = 0;
        for (int bit = 0; bit < 8; ++bit) {
            const BinaryTest& t = pattern_[static_cast<size_t>(byte * 8 + bit)];
            if (sample(t.x1, t.y1) < sample(t.x2, t.y2)) value |= static_cast<uint8_t>(1u << bit);
        }
        out[byte] = value;
    }
}

}  // namespace slam
