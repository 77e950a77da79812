#pragma once
// Choosing the governor's operating points from the Pareto front.
//
// Rule: the first profile is the fastest front point inside the constraint
// box (the best tracking the flight budget allows). Each next profile is the
// fastest front point, inside the box, that buys at least `minFlightGainS`
// more flight time than the previous one: every step down the governor takes
// trades the least frame rate for a noticeable gain in endurance. Stops after
// `count` profiles or when the front runs out.
//
// Points measured throttled (DesignPoint::throttled: the board did not hold
// the frequencies the configuration asks for) are left out of that front
// unless `allowThrottled`: a profile asking for a frequency the board could
// not hold would promise a frame rate and power it does not deliver. Pure;
// thread-safe.

#include <vector>

#include "dse/design_point.h"
#include "dse/flight_time.h"
#include "dse/pareto.h"

namespace dse {

struct ChoiceRule {
    int count = 3;
    double minFlightGainS = 8.0;
    bool allowThrottled = false;  // slam-dse --allow-throttled
};

// Indices of the points the rule lets take part in the front and the choice:
// all of them, or with !allowThrottled those not throttled. Increasing order.
std::vector<size_t> eligiblePoints(const std::vector<DesignPoint>& points,
                                   const ChoiceRule& rule);

// Indices into `points`, fastest first.
std::vector<size_t> chooseProfiles(const std::vector<DesignPoint>& points,
                                   const ConstraintBox& box, const FlightBudget& budget,
                                   const ChoiceRule& rule);

}  // namespace dse
