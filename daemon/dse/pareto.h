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
// increasing fps along the front). Of exact duplicates (equal fps and equal
// power: e.g. map1 predicted at every LITTLE frequency, since map1 leaves the
// LITTLE cores idle) the front keeps one, the first in `points` (exploration
// order), which is also the one the profile choice would take.
std::vector<size_t> paretoFront(const std::vector<DesignPoint>& points);

// The same over the points at `candidates` only (the others neither join nor
// dominate), e.g. the points that held their frequencies.
std::vector<size_t> paretoFront(const std::vector<DesignPoint>& points,
                                const std::vector<size_t>& candidates);

// The subset of `indices` whose points lie inside the box, order kept.
std::vector<size_t> insideBox(const std::vector<DesignPoint>& points,
                              const std::vector<size_t>& indices, const ConstraintBox& box);

}  // namespace dse
