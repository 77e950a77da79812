#pragma once
// FNV-1a 64: the checksum of vocabulary and map files and the vocabulary's
// identity. Chosen over CRC32 for its 64 bits (a map's record of its
// vocabulary should not collide) and its few lines; it guards against
// corruption, not against tampering.

#include <cstddef>
#include <cstdint>

namespace slam::detail {

class Fnv1a64 {
public:
    static constexpr std::uint64_t kBasis = 0xcbf29ce484222325ULL;  // the standard offset basis
    Fnv1a64() = default;
    // Another offset basis: only to verify files written with one (map file v1).
    explicit Fnv1a64(std::uint64_t basis) : hash_(basis) {}

    void update(const std::uint8_t* data, std::size_t size) {
        std::uint64_t h = hash_;
        for (std::size_t i = 0; i < size; ++i) {
            h ^= data[i];
            h *= 0x100000001b3ULL;
        }
        hash_ = h;
    }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = kBasis;
};

}  // namespace slam::detail
