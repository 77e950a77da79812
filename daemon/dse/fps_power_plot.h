#pragma once
// The exploration plot in the style of the paper's Fig. 4: every point as fps
// against power, coloured by mapping, the Pareto curve, the constraint box
// and the chosen profiles marked and named. Pure functions.

#include <string>

#include "dse/analysis.h"
#include "dse/pareto.h"
#include "dse/plot_canvas.h"
#include "kpn/result.h"

namespace dse {

// Plot size in pixels.
inline constexpr double kPlotWidth = 720, kPlotHeight = 480;

void plotFpsPower(const Analysis& analysis, const ConstraintBox& box, const std::string& title,
                  PlotCanvas& canvas);

// Writes the plot as PNG when `path` ends in .png, else as SVG.
kpn::Status savePlot(const Analysis& analysis, const ConstraintBox& box, const std::string& title,
                     const std::string& path);

}  // namespace dse
