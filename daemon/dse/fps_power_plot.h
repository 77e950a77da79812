#pragma once
// The exploration plot in the style of the paper's Fig. 4: every point as fps
// against power, coloured by mapping, the Pareto curve, the constraint box
// and the chosen profiles marked and named. Pure function.

#include <string>

#include "dse/analysis.h"
#include "dse/pareto.h"

namespace dse {

std::string plotFpsPower(const Analysis& analysis, const ConstraintBox& box,
                         const std::string& title);

}  // namespace dse
