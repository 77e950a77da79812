#pragma once
// Rotation consistency check of ORB-SLAM2: between two views every correct
// match turns its keypoint by about the same in-plane angle, so the matches
// whose orientation change falls outside the main modes of a histogram of
// those changes are outliers.
// Thread-compatible value type.

#include <vector>

#include "slam/match/match_thresholds.h"

namespace slam {

class RotationHistogram {
public:
    // bins >= 1 cover [0, 360) degrees evenly (HISTO_LENGTH: 12 deg each).
    explicit RotationHistogram(int bins = HISTO_LENGTH);

    // angleDiffDeg: any angle (wrapped into [0, 360)), usually
    // angle(view 1) - angle(view 2). matchIndex: the caller's id of the match.
    void add(float angleDiffDeg, int matchIndex);

    // Match ids to keep, ascending: those in the up to three most voted
    // bins (ORB-SLAM2's rule: a second or third bin only with at least 10 %
    // of the votes of the first; ties between bins go to the lower bin), and
    // those in the two bins next to the most voted one: one rotation's votes
    // straddle a bin edge whenever it lies near one, and with 12 deg bins the
    // smaller side is often under 10 %.
    std::vector<int> keepTopThree() const;
    // The complement: ids to discard, ascending.
    std::vector<int> rejected() const;

    int bins() const { return static_cast<int>(bins_.size()); }
    int binOf(float angleDiffDeg) const;

private:
    std::vector<bool> keptBins() const;
    std::vector<std::vector<int>> bins_;
};

// Convenience: indices i of angleDiffsDeg that pass the check, ascending.
std::vector<int> rotationConsistentIndices(const std::vector<float>& angleDiffsDeg,
                                           int bins = HISTO_LENGTH);

}  // namespace slam
