#pragma once
// Pareto front (maximise fps, minimise power) and the flight constraint box.
// Pure functions over plain points; thread-safe.

#include <vector>

#include "dse/design_point.h"

namespace dse {

struct ConstraintBox {
    double minFps = 10.0;
    double maxFps = 20.0;
    double minPowerW = 9.0;
    double maxPowerW = 12.0;

    bool contains(const DesignPoint& p) const {
        return p.fps >= minFps && p.fps <= maxFps && p.powerW >= minPowerW &&
               p.powerW <= maxPowerW;
    }
};

// True when `a` is at least as good as `b` in both objectives and better in one.
bool dominates(const DesignPoint& a, const DesignPoint& b);

// Indices of the non-dominated points, sorted by increasing power (and
// increasing fps along the front). Exact duplicates are all kept.
std::vector<size_t> paretoFront(const std::vector<DesignPoint>& points);

// The subset of `indices` whose points lie inside the box, order kept.
std::vector<size_t> insideBox(const std::vector<DesignPoint>& points,
                              const std::vector<size_t>& indices, const ConstraintBox& box);

}  // namespace dse
