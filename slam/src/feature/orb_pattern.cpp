#include "feature/orb_pattern.h"

#include <cmath>
#include <set>
#include <tuple>

namespace slam {
namespace {

// splitmix64 (Steele et al., 2014): tiny, seedable and fully specified, unlike
// the standard library distributions whose output is implementation-defined.
class SplitMix64 {
public:
    explicit SplitMix64(uint64_t seed) : state_(seed) {}
    uint64_t next() {
        uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }

private:
    uint64_t state_;
};

// Standard normal sample as the Irwin-Hall sum of 12 uniforms minus 6: only
// exact IEEE additions of 53-bit fractions, so the result is the same on every
// platform (a Box-Muller transform would depend on libm's log and cos).
double gaussian(SplitMix64& rng) {
    double sum = 0.0;
    for (int i = 0; i < 12; ++i) sum += static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
    return sum - 6.0;
}

}  // namespace

std::array<BinaryTest, kOrbTests> orbSamplingPattern() {
    constexpr double kSigma = 31.0 / 5.0;
    constexpr int kR2 = kOrbPatternRadius * kOrbPatternRadius;
    SplitMix64 rng(0x6B706E736C616D31ULL);  // "kpnslam1"

    auto drawPoint = [&](int& x, int& y) {
        do {
            x = static_cast<int>(std::floor(gaussian(rng) * kSigma + 0.5));
            y = static_cast<int>(std::floor(gaussian(rng) * kSigma + 0.5));
        } while (x * x + y * y > kR2);
    };

    std::array<BinaryTest, kOrbTests> pattern{};
    std::set<std::tuple<int, int, int, int>> seen;
    for (int i = 0; i < kOrbTests;) {
        int x1, y1, x2, y2;
        drawPoint(x1, y1);
        drawPoint(x2, y2);
        // A test between a point and itself is always 0; a repeated (or
        // mirrored) pair duplicates (or negates) a bit. Both waste a bit.
        if ((x1 == x2 && y1 == y2) || seen.count({x1, y1, x2, y2}) || seen.count({x2, y2, x1, y1}))
            continue;
        seen.insert({x1, y1, x2, y2});
        pattern[static_cast<size_t>(i++)] = {static_cast<int8_t>(x1), static_cast<int8_t>(y1),
                                             static_cast<int8_t>(x2), static_cast<int8_t>(y2)};
    }
    return pattern;
}

}  // namespace slam
