#pragma once
// SplitMix64: a tiny PRNG whose output is fully specified, so vocabulary
// training and the synthetic training images are bit-identical on every
// platform (std::uniform_*_distribution is implementation-defined).
// Not thread-safe: one instance per thread of use.

#include <cstdint>

namespace slam {

class SeededRandom {
public:
    // The seed goes through the SplitMix finaliser first: SplitMix64 walks a
    // fixed sequence, so raw seeds s and s + 0x9e37.. would give one stream
    // shifted by a draw, and nearby seeds nearly shifted ones.
    explicit SeededRandom(std::uint64_t seed) : state_(mix(seed)) {}

    std::uint64_t next() { return mix(state_ += 0x9e3779b97f4a7c15ULL); }

    // Uniform integer in [0, bound); bound > 0. The modulo bias is below
    // 2^-40 for the bounds used here and is the same everywhere.
    std::uint64_t below(std::uint64_t bound) { return next() % bound; }

    // Uniform integer in [lo, hi].
    int range(int lo, int hi) {
        return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo) + 1));
    }

    // Uniform double in [0, 1) from the top 53 bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }

    std::uint64_t state_;
};

}  // namespace slam
