#pragma once
// Hamming distance between 256-bit ORB descriptors. Inline: it is the
// innermost operation of every matcher.

#include <bit>
#include <cassert>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>

namespace slam {

inline constexpr int kDescriptorBytes = 32;
inline constexpr int kMaxDescriptorDistance = 256;

// Bits set in a 64-bit word. Where the target has a population-count
// instruction std::popcount is that instruction; baseline x86-64 (no
// -mpopcnt) and 32-bit ARM would call libgcc's generic __popcountdi2 instead
// (2.4 % of all CPU on KITTI, measured), so there the classic SWAR sum is
// inlined.
inline int popcount64(uint64_t v) {
#if defined(__POPCNT__) || defined(__aarch64__)
    return std::popcount(v);
#else
    v = v - ((v >> 1) & 0x5555555555555555ULL);
    v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
    v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
    return static_cast<int>((v * 0x0101010101010101ULL) >> 56);
#endif
}

// a, b: 32 bytes each. memcpy keeps unaligned rows legal and compiles to
// plain 64-bit loads.
inline int descriptorDistance(const uint8_t* a, const uint8_t* b) {
    int distance = 0;
    for (int w = 0; w < kDescriptorBytes / 8; ++w) {
        uint64_t x, y;
        std::memcpy(&x, a + 8 * w, 8);
        std::memcpy(&y, b + 8 * w, 8);
        distance += popcount64(x ^ y);
    }
    return distance;
}

// a, b: one row each of a CV_8U descriptor matrix (1 x 32).
inline int descriptorDistance(const cv::Mat& a, const cv::Mat& b) {
    assert(a.type() == CV_8U && b.type() == CV_8U &&
           a.total() == static_cast<size_t>(kDescriptorBytes) &&
           b.total() == static_cast<size_t>(kDescriptorBytes));
    return descriptorDistance(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}

}  // namespace slam
