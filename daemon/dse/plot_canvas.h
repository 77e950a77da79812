#pragma once
// The drawing surface of the exploration plot: SVG (SvgWriter) or a PNG
// raster (PngCanvas, OpenCV). Colours are "#rrggbb" or "none"; coordinates
// are pixels from the top left. Single-threaded.

#include <string>
#include <utility>
#include <vector>

#include "kpn/result.h"

namespace dse {

class PlotCanvas {
public:
    virtual ~PlotCanvas() = default;
    virtual void line(double x1, double y1, double x2, double y2, const std::string& stroke,
                      double width = 1.0, const std::string& dash = "") = 0;
    virtual void rect(double x, double y, double w, double h, const std::string& fill,
                      const std::string& stroke, double opacity = 1.0) = 0;
    virtual void circle(double cx, double cy, double r, const std::string& fill,
                        const std::string& stroke = "none") = 0;
    virtual void polyline(const std::vector<std::pair<double, double>>& points,
                          const std::string& stroke, double width = 1.0) = 0;
    // anchor: start, middle or end; rotate in degrees (only -90 on PNG).
    virtual void text(double x, double y, const std::string& s, double size = 12.0,
                      const std::string& anchor = "start", double rotate = 0.0) = 0;
    virtual kpn::Status save(const std::string& path) const = 0;
};

}  // namespace dse
