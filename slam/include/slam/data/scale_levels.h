#pragma once
// Per-level scale factors of the ORB pyramid, derived once from OrbParams and
// shared read-only by frames, keyframes and matching.

#include <cmath>
#include <vector>

#include "slam/feature/orb_params.h"

namespace slam {

struct ScaleLevels {
    int levels = 8;
    float scaleFactor = 1.2f;
    float logScaleFactor = std::log(1.2f);
    std::vector<float> scale, invScale, sigma2, invSigma2;

    static ScaleLevels fromParams(const OrbParams& p) {
        ScaleLevels s;
        s.levels = p.nLevels;
        s.scaleFactor = p.scaleFactor;
        s.logScaleFactor = std::log(p.scaleFactor);
        s.scale.resize(static_cast<size_t>(p.nLevels));
        s.invScale.resize(s.scale.size());
        s.sigma2.resize(s.scale.size());
        s.invSigma2.resize(s.scale.size());
        float f = 1.0f;
        for (size_t i = 0; i < s.scale.size(); ++i) {
            s.scale[i] = f;
            s.invScale[i] = 1.0f / f;
            s.sigma2[i] = f * f;
            s.invSigma2[i] = 1.0f / (f * f);
            f *= p.scaleFactor;
        }
        return s;
    }

    // Pyramid level at which a point at distance `dist` is expected, given the
    // maximum distance at which it stays observable.
    int predictLevel(double dist, double maxDistance) const {
        const double ratio = maxDistance / dist;
        int level = static_cast<int>(std::ceil(std::log(ratio) / static_cast<double>(logScaleFactor)));
        if (level < 0) level = 0;
        if (level >= levels) level = levels - 1;
        return level;
    }
};

}  // namespace slam
