#include "dse/profile_choice.h"

#include <algorithm>

namespace dse {

std::vector<size_t> eligiblePoints(const std::vector<DesignPoint>& points,
                                   const ChoiceRule& rule) {
    std::vector<size_t> out;
    for (size_t i = 0; i < points.size(); ++i)
        if (rule.allowThrottled || !points[i].throttled) out.push_back(i);
    return out;
}

std::vector<size_t> chooseProfiles(const std::vector<DesignPoint>& points,
                                   const ConstraintBox& box, const FlightBudget& budget,
                                   const ChoiceRule& rule) {
    std::vector<size_t> candidates =
        insideBox(points, paretoFront(points, eligiblePoints(points, rule)), box);
    // Fastest first; on the front, faster also means more power.
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&](size_t a, size_t b) { return points[a].fps > points[b].fps; });
    std::vector<size_t> chosen;
    for (size_t i : candidates) {
        if (static_cast<int>(chosen.size()) >= rule.count) break;
        if (chosen.empty()) {
            chosen.push_back(i);
            continue;
        }
        const double previous = flightTimeSeconds(budget, points[chosen.back()].powerW);
        if (flightTimeSeconds(budget, points[i].powerW) - previous >= rule.minFlightGainS)
            chosen.push_back(i);
    }
    return chosen;
}

}  // namespace dse
