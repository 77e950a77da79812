#pragma once
// FNV-1a 64: the vocabulary file checksum and identity. Chosen over CRC32 for
// its 64 bits (a map's record of its vocabulary should not collide) and its
// few lines; it guards against corruption, not against tampering.

#include <cstddef>
#include <cstdint>

namespace slam::vocab_detail {

class Fnv1a64 {
public:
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
    std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace slam::vocab_detail
