#pragma once
// A minimal SVG 1.1 document builder: enough for line charts and scatter
// plots, with text escaped. Single-threaded value type.

#include <string>
#include <vector>

#include "dse/plot_canvas.h"
#include "kpn/result.h"

namespace dse {

class SvgWriter : public PlotCanvas {
public:
    SvgWriter(double width, double height);

    void line(double x1, double y1, double x2, double y2, const std::string& stroke,
              double width = 1.0, const std::string& dash = "") override;
    void rect(double x, double y, double w, double h, const std::string& fill,
              const std::string& stroke, double opacity = 1.0) override;
    void circle(double cx, double cy, double r, const std::string& fill,
                const std::string& stroke = "none") override;
    void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke,
                  double width = 1.0) override;
    void text(double x, double y, const std::string& s, double size = 12.0,
              const std::string& anchor = "start", double rotate = 0.0) override;

    std::string str() const;
    kpn::Status save(const std::string& path) const override;

private:
    double width_;
    double height_;
    std::string body_;
};

}  // namespace dse
