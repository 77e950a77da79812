#include "slam/match/rotation_histogram.h"

#include <algorithm>
#include <cmath>

namespace slam {

RotationHistogram::RotationHistogram(int bins) : bins_(static_cast<size_t>(std::max(1, bins))) {}

int RotationHistogram::binOf(float angleDiffDeg) const {
    float a = std::fmod(angleDiffDeg, 360.0f);
    if (a < 0.0f) a += 360.0f;
    const int n = bins();
    const int bin = static_cast<int>(a * static_cast<float>(n) / 360.0f);
    return std::clamp(bin, 0, n - 1);  // a may round up to 360 exactly
}

void RotationHistogram::add(float angleDiffDeg, int matchIndex) {
    if (!std::isfinite(angleDiffDeg)) angleDiffDeg = 0.0f;
    bins_[static_cast<size_t>(binOf(angleDiffDeg))].push_back(matchIndex);
}

std::vector<bool> RotationHistogram::keptBins() const {
    // The three largest bins by count, lower bin first on ties.
    int best[3] = {-1, -1, -1};
    auto count = [&](int b) {
        return b < 0 ? 0 : static_cast<int>(bins_[static_cast<size_t>(b)].size());
    };
    for (int b = 0; b < bins(); ++b) {
        const int n = count(b);
        if (n == 0) continue;
        if (n > count(best[0])) {
            best[2] = best[1];
            best[1] = best[0];
            best[0] = b;
        } else if (n > count(best[1])) {
            best[2] = best[1];
            best[1] = b;
        } else if (n > count(best[2])) {
            best[2] = b;
        }
    }
    std::vector<bool> kept(bins_.size(), false);
    if (best[0] < 0) return kept;
    const int n = bins();
    kept[static_cast<size_t>(best[0])] = true;
    kept[static_cast<size_t>((best[0] + 1) % n)] = true;
    kept[static_cast<size_t>((best[0] + n - 1) % n)] = true;
    // ORB-SLAM2 drops the third bin with the second when the second is weak.
    const float minVotes = 0.1f * static_cast<float>(count(best[0]));
    if (best[1] >= 0 && static_cast<float>(count(best[1])) >= minVotes) {
        kept[static_cast<size_t>(best[1])] = true;
        if (best[2] >= 0 && static_cast<float>(count(best[2])) >= minVotes)
            kept[static_cast<size_t>(best[2])] = true;
    }
    return kept;
}

std::vector<int> RotationHistogram::keepTopThree() const {
    const std::vector<bool> kept = keptBins();
    std::vector<int> out;
    for (size_t b = 0; b < bins_.size(); ++b)
        if (kept[b]) out.insert(out.end(), bins_[b].begin(), bins_[b].end());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<int> RotationHistogram::rejected() const {
    const std::vector<bool> kept = keptBins();
    std::vector<int> out;
    for (size_t b = 0; b < bins_.size(); ++b)
        if (!kept[b]) out.insert(out.end(), bins_[b].begin(), bins_[b].end());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<int> rotationConsistentIndices(const std::vector<float>& angleDiffsDeg, int bins) {
    RotationHistogram histogram(bins);
    for (size_t i = 0; i < angleDiffsDeg.size(); ++i)
        histogram.add(angleDiffsDeg[i], static_cast<int>(i));
    return histogram.keepTopThree();
}

}  // namespace slam
