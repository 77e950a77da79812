#pragma once
// The exploration's analysis, independent of where the points came from
// (predicted or measured): flight time of every point, the Pareto front, the
// front inside the constraint box and the chosen profiles. Points measured
// throttled take part in the front and the choice only when the rule allows
// them (ChoiceRule::allowThrottled); they are listed either way. Plain value
// type.

#include <string>
#include <vector>

#include "dse/design_point.h"
#include "dse/flight_time.h"
#include "dse/pareto.h"
#include "dse/profile_choice.h"

namespace dse {

struct Analysis {
    std::vector<DesignPoint> points;
    std::vector<double> flightS;    // per point
    std::vector<size_t> front;      // indices, increasing power (of the eligible points)
    std::vector<size_t> frontInBox;
    std::vector<size_t> chosen;     // fastest first
    std::vector<std::string> chosenNames;
    size_t throttled = 0;           // points measured throttled
    bool throttledAllowed = false;  // whether those took part in front and choice
};

Analysis analyse(std::vector<DesignPoint> points, const ConstraintBox& box,
                 const FlightBudget& budget, const ChoiceRule& rule,
                 const std::vector<std::string>& names);

// Text tables for the terminal and docs/dse.md (Markdown pipes). When any
// point was measured throttled, a last column "throttled" marks them.
std::string formatAllPoints(const Analysis& a, const ConstraintBox& box);
std::string formatFront(const Analysis& a, const ConstraintBox& box);
// In the form of the paper's Table II: profile, mapping, frequencies, fps,
// power, flight time.
std::string formatTableII(const Analysis& a);

}  // namespace dse
