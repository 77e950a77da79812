#include "dse/pareto.h"

#include <algorithm>

namespace dse {

bool dominates(const DesignPoint& a, const DesignPoint& b) {
    const bool noWorse = a.fps >= b.fps && a.powerW <= b.powerW;
    const bool better = a.fps > b.fps || a.powerW < b.powerW;
    return noWorse && better;
}

std::vector<size_t> paretoFront(const std::vector<DesignPoint>& points) {
    std::vector<size_t> all(points.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;
    return paretoFront(points, all);
}

std::vector<size_t> paretoFront(const std::vector<DesignPoint>& points,
                                const std::vector<size_t>& candidates) {
    // O(n^2) is fine: an exploration has tens to hundreds of points.
    std::vector<size_t> front;
    for (size_t i : candidates) {
        bool dominated = false;
        for (size_t j : candidates) {
            if (j == i) continue;
            // An exact duplicate earlier in `points` stands for this one.
            const bool same =
                points[j].fps == points[i].fps && points[j].powerW == points[i].powerW;
            if (dominates(points[j], points[i]) || (same && j < i)) {
                dominated = true;
                break;
            }
        }
        if (!dominated) front.push_back(i);
    }
    std::stable_sort(front.begin(), front.end(), [&](size_t a, size_t b) {
        if (points[a].powerW != points[b].powerW) return points[a].powerW < points[b].powerW;
        if (points[a].fps != points[b].fps) return points[a].fps < points[b].fps;
        return a < b;
    });
    return front;
}

std::vector<size_t> insideBox(const std::vector<DesignPoint>& points,
                              const std::vector<size_t>& indices, const ConstraintBox& box) {
    std::vector<size_t> out;
    for (size_t i : indices)
        if (box.contains(points[i])) out.push_back(i);
    return out;
}

}  // namespace dse
