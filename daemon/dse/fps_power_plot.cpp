#include "dse/fps_power_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "dse/png_canvas.h"
#include "dse/svg_writer.h"

namespace dse {

namespace {

constexpr double kWidth = kPlotWidth, kHeight = kPlotHeight;
constexpr double kLeft = 70, kRight = 160, kTop = 40, kBottom = 60;

// Round axis limits out to a tick step.
void niceRange(double lo, double hi, double step, double* outLo, double* outHi) {
    *outLo = std::floor(lo / step) * step;
    *outHi = std::ceil(hi / step) * step;
    if (*outHi <= *outLo) *outHi = *outLo + step;
}

std::string whole(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.0f", v);
    return buf;
}

}  // namespace

void plotFpsPower(const Analysis& a, const ConstraintBox& box, const std::string& title,
                  PlotCanvas& svg) {
    double pLo = box.minPowerW, pHi = box.maxPowerW, fLo = box.minFps, fHi = box.maxFps;
    for (const auto& p : a.points) {
        pLo = std::min(pLo, p.powerW);
        pHi = std::max(pHi, p.powerW);
        fLo = std::min(fLo, p.fps);
        fHi = std::max(fHi, p.fps);
    }
    niceRange(pLo, pHi, 1.0, &pLo, &pHi);
    niceRange(fLo, fHi, 2.0, &fLo, &fHi);
    const double plotW = kWidth - kLeft - kRight, plotH = kHeight - kTop - kBottom;
    auto X = [&](double w) { return kLeft + (w - pLo) / (pHi - pLo) * plotW; };
    auto Y = [&](double f) { return kTop + plotH - (f - fLo) / (fHi - fLo) * plotH; };

    svg.text(kLeft + plotW / 2, 24, title, 15, "middle");
    // Constraint box first, so points draw over it.
    svg.rect(X(box.minPowerW), Y(box.maxFps), X(box.maxPowerW) - X(box.minPowerW),
             Y(box.minFps) - Y(box.maxFps), "#9fd89f", "#2e8b2e", 0.25);
    for (double w = pLo; w <= pHi + 1e-9; w += 1.0) {
        svg.line(X(w), kTop, X(w), kTop + plotH, "#e0e0e0");
        svg.text(X(w), kTop + plotH + 18, whole(w), 11, "middle");
    }
    for (double f = fLo; f <= fHi + 1e-9; f += 2.0) {
        svg.line(kLeft, Y(f), kLeft + plotW, Y(f), "#e0e0e0");
        svg.text(kLeft - 8, Y(f) + 4, whole(f), 11, "end");
    }
    svg.line(kLeft, kTop + plotH, kLeft + plotW, kTop + plotH, "black");
    svg.line(kLeft, kTop, kLeft, kTop + plotH, "black");
    svg.text(kLeft + plotW / 2, kHeight - 18, "Average power (W)", 13, "middle");
    svg.text(20, kTop + plotH / 2, "Frame rate (fps)", 13, "middle", -90);

    static const char* kColours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b"};
    std::map<std::string, std::string> colour;
    for (const auto& p : a.points)
        if (!colour.count(p.config.mapping))
            colour[p.config.mapping] = kColours[colour.size() % 5];
    for (const auto& p : a.points) {
        if (!p.throttled) {
            svg.circle(X(p.powerW), Y(p.fps), 3.5, colour[p.config.mapping]);
            continue;
        }
        // Throttled while measured: a cross, so it reads as "not held".
        const double x = X(p.powerW), y = Y(p.fps), d = 4.0;
        svg.line(x - d, y - d, x + d, y + d, colour[p.config.mapping], 1.5);
        svg.line(x - d, y + d, x + d, y - d, colour[p.config.mapping], 1.5);
    }

    std::vector<std::pair<double, double>> curve;
    for (size_t i : a.front) curve.emplace_back(X(a.points[i].powerW), Y(a.points[i].fps));
    svg.polyline(curve, "#d62728", 1.5);
    for (size_t k = 0; k < a.chosen.size(); ++k) {
        const auto& p = a.points[a.chosen[k]];
        svg.circle(X(p.powerW), Y(p.fps), 7, "none", "#d62728");
        const std::string label = k < a.chosenNames.size() ? a.chosenNames[k] : "";
        svg.text(X(p.powerW) - 10, Y(p.fps) - 9, label, 13, "end");
    }

    // Legend.
    double ly = kTop + 10;
    const double lx = kLeft + plotW + 20;
    for (const auto& [mapping, c] : colour) {
        svg.circle(lx, ly, 4, c);
        svg.text(lx + 10, ly + 4, mapping, 12);
        ly += 18;
    }
    svg.line(lx - 6, ly, lx + 6, ly, "#d62728", 1.5);
    svg.text(lx + 10, ly + 4, "Pareto front", 12);
    ly += 18;
    svg.circle(lx, ly, 6, "none", "#d62728");
    svg.text(lx + 10, ly + 4, "chosen profiles", 12);
    ly += 18;
    svg.rect(lx - 6, ly - 6, 12, 12, "#9fd89f", "#2e8b2e", 0.25);
    svg.text(lx + 10, ly + 4, "constraints", 12);
    if (a.throttled > 0) {
        ly += 18;
        svg.line(lx - 4, ly - 4, lx + 4, ly + 4, "#7f7f7f", 1.5);
        svg.line(lx - 4, ly + 4, lx + 4, ly - 4, "#7f7f7f", 1.5);
        svg.text(lx + 10, ly + 4, a.throttledAllowed ? "throttled" : "throttled (left out)", 12);
    }
}

kpn::Status savePlot(const Analysis& analysis, const ConstraintBox& box, const std::string& title,
                     const std::string& path) {
    const bool png = path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0;
    if (png) {
        PngCanvas canvas(static_cast<int>(kWidth), static_cast<int>(kHeight));
        plotFpsPower(analysis, box, title, canvas);
        return canvas.save(path);
    }
    SvgWriter canvas(kWidth, kHeight);
    plotFpsPower(analysis, box, title, canvas);
    return canvas.save(path);
}

}  // namespace dse
