#pragma once
// 256-bit descriptors as four 64-bit words; their Hamming distance is the
// matchers' (two vector bit counts, see slam/match/descriptor.h).

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "slam/match/descriptor.h"

namespace slam::vocab_detail {

using Descriptor = std::array<std::uint64_t, 4>;

inline Descriptor loadDescriptor(const std::uint8_t* bytes) {
    // Byte order is irrelevant to Hamming distances and majorities as long as
    // storing reverses loading, which memcpy both ways guarantees.
    Descriptor d;
    std::memcpy(d.data(), bytes, sizeof(d));
    return d;
}

inline void storeDescriptor(const Descriptor& d, std::uint8_t* bytes) {
    std::memcpy(bytes, d.data(), sizeof(d));
}

inline int hamming(const Descriptor& a, const Descriptor& b) {
    return descriptorDistance(reinterpret_cast<const std::uint8_t*>(a.data()),
                              reinterpret_cast<const std::uint8_t*>(b.data()));
}

// Descriptor matrices must be N x 32 CV_8U (or empty); anything else is a
// caller bug that would otherwise read out of bounds.
inline void checkDescriptorMat(const cv::Mat& m, const char* who) {
    if (m.empty()) return;
    if (m.type() != CV_8UC1 || m.cols != 32 || m.dims != 2)
        throw std::invalid_argument(std::string(who) +
                                    ": descriptors must be an N x 32 CV_8U matrix, got " +
                                    std::to_string(m.rows) + " x " + std::to_string(m.cols) +
                                    " of type " + std::to_string(m.type()));
}

}  // namespace slam::vocab_detail
