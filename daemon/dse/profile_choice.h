#pragma once
// Choosing the governor's operating points from the Pareto front.
//
// Rule: the first profile is the fastest front point inside the constraint
// box (the best tracking the flight budget allows). Each next profile is the
// fastest front point, inside the box, that buys at least `minFlightGainS`
// more flight time than the previous one: every step down the governor takes
// trades the least frame rate for a noticeable gain in endurance. Stops after
// `count` profiles or when the front runs out. Pure; thread-safe.

#include <vector>

#include "dse/design_point.h"
#include "dse/flight_time.h"
#include "dse/pareto.h"

namespace dse {

struct ChoiceRule {
    int count = 3;
    double minFlightGainS = 8.0;
};

// Indices into `points`, fastest first.
std::vector<size_t> chooseProfiles(const std::vector<DesignPoint>& points,
                                   const ConstraintBox& box, const FlightBudget& budget,
                                   const ChoiceRule& rule);

}  // namespace dse
