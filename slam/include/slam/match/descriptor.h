#pragma once
// Hamming distance between 256-bit ORB descriptors. Inline: it is the
// innermost operation of every matcher.

#include <bit>
#include <cassert>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>

#if defined(__ARM_NEON)
#include <arm_neon.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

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

namespace detail {

// a, b: 32 bytes each, as four 64-bit words. memcpy keeps unaligned rows
// legal and compiles to plain 64-bit loads. The portable version, and the
// baseline that bench_descriptor compares the vector ones against.
inline int descriptorDistanceWords(const uint8_t* a, const uint8_t* b) {
    int distance = 0;
    for (int w = 0; w < kDescriptorBytes / 8; ++w) {
        uint64_t x, y;
        std::memcpy(&x, a + 8 * w, 8);
        std::memcpy(&y, b + 8 * w, 8);
        distance += popcount64(x ^ y);
    }
    return distance;
}

}  // namespace detail

// a, b: 32 bytes each (any alignment). Two 16-byte vectors where the target
// has them: NEON counts bits per byte itself (vcnt; the XU4's armhf build
// and aarch64); SSE2, baseline x86-64, has no bit count, so the SWAR steps
// run on all 32 bytes at once and psadbw adds the bytes up. Both are exact,
// so every match is the same as with the word version.
inline int descriptorDistance(const uint8_t* a, const uint8_t* b) {
#if defined(__ARM_NEON)
    const uint8x16_t x0 = veorq_u8(vld1q_u8(a), vld1q_u8(b));
    const uint8x16_t x1 = veorq_u8(vld1q_u8(a + 16), vld1q_u8(b + 16));
    const uint8x16_t bytes = vaddq_u8(vcntq_u8(x0), vcntq_u8(x1));  // <= 16 per byte
    const uint64x2_t sums = vpaddlq_u32(vpaddlq_u16(vpaddlq_u8(bytes)));
    return static_cast<int>(vgetq_lane_u64(sums, 0) + vgetq_lane_u64(sums, 1));
#elif defined(__SSE2__)
    const __m128i m1 = _mm_set1_epi8(0x55), m2 = _mm_set1_epi8(0x33), m4 = _mm_set1_epi8(0x0f);
    // Bits set per byte (0..8). The 64-bit shifts carry bits across byte
    // boundaries only into positions that the masks clear.
    auto perByte = [&](__m128i v) {
        v = _mm_sub_epi8(v, _mm_and_si128(_mm_srli_epi64(v, 1), m1));
        v = _mm_add_epi8(_mm_and_si128(v, m2), _mm_and_si128(_mm_srli_epi64(v, 2), m2));
        return _mm_and_si128(_mm_add_epi8(v, _mm_srli_epi64(v, 4)), m4);
    };
    const __m128i x0 = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a)),
                                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(b)));
    const __m128i x1 = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(a + 16)),
                                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + 16)));
    const __m128i sums = _mm_sad_epu8(_mm_add_epi8(perByte(x0), perByte(x1)), _mm_setzero_si128());
    return _mm_cvtsi128_si32(sums) + _mm_cvtsi128_si32(_mm_unpackhi_epi64(sums, sums));
#else
    return detail::descriptorDistanceWords(a, b);
#endif
}

// a, b: one row each of a CV_8U descriptor matrix (1 x 32).
inline int descriptorDistance(const cv::Mat& a, const cv::Mat& b) {
    assert(a.type() == CV_8U && b.type() == CV_8U &&
           a.total() == static_cast<size_t>(kDescriptorBytes) &&
           b.total() == static_cast<size_t>(kDescriptorBytes));
    return descriptorDistance(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}

}  // namespace slam
