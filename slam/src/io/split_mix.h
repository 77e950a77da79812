#pragma once
// SplitMix64: a tiny seeded generator whose output is fixed by its algorithm,
// unlike std::*_distribution, so synthetic scenes are bit-identical on every
// platform and standard library. Not thread-safe; one per use.

#include <cstdint>

namespace slam::detail {

class SplitMix {
public:
    explicit SplitMix(uint64_t seed) : state_(seed) {}

    uint64_t next() {
        uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    int integer(int lo, int hi) {  // inclusive
        return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1));
    }

private:
    uint64_t state_;
};

// Combines a seed with an index into an independent seed (e.g. per frame).
inline uint64_t mixSeed(uint64_t seed, uint64_t index) {
    SplitMix m(seed ^ (index * 0xd1b54a32d192ed03ull));
    m.next();
    return m.next();
}

}  // namespace slam::detail
