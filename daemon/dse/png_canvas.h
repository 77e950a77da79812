#pragma once
// A PlotCanvas that rasterises with OpenCV and saves PNG, for viewers without
// SVG support. Dashes are drawn solid. Single-threaded value type.

#include <opencv2/core.hpp>

#include "dse/plot_canvas.h"

namespace dse {

class PngCanvas : public PlotCanvas {
public:
    PngCanvas(int width, int height);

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
    kpn::Status save(const std::string& path) const override;

private:
    cv::Mat image_;
};

}  // namespace dse
