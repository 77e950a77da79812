#include "slam/io/trajectory_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace slam {

namespace {

const cv::Scalar kGroundTruth(60, 60, 60);  // BGR
const cv::Scalar kEstimate(30, 30, 220);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kText(0, 0, 0);

// 1, 2 or 5 times a power of ten, about a sixth of the span.
double niceStep(double span) {
    const double raw = std::max(span, 1e-6) / 6.0;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * p >= raw) return m * p;
    return 10.0 * p;
}

std::string label(double v, double step) {
    if (std::abs(v) < 1e-6 * step) v = 0.0;  // no "-0"
    char buf[32];
    const int digits = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

}  // namespace

cv::Mat drawTrajectoryPlot(const std::vector<Eigen::Vector3d>& gt,
                           const std::vector<Eigen::Vector3d>& est,
                           const TrajectoryPlotOptions& o) {
    cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
    const std::vector<Eigen::Vector3d>& ref = gt.empty() ? est : gt;
    if (ref.empty()) return img;

    int ha = o.horizontalAxis, va = o.verticalAxis;
    if (ha < 0 || va < 0 || ha > 2 || va > 2 || ha == va) {
        Eigen::Vector3d lo = ref[0], hi = ref[0];
        for (const auto& p : ref) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        const Eigen::Vector3d span = hi - lo;
        int drop = 0;
        for (int k = 1; k < 3; ++k)
            if (span[k] < span[drop]) drop = k;
        ha = drop == 0 ? 1 : 0;
        va = drop == 2 ? 1 : 2;
    }
    double x0 = ref[0][ha], x1 = x0, y0 = ref[0][va], y1 = y0;
    for (const auto* list : {&gt, &est})
        for (const auto& p : *list) {
            x0 = std::min(x0, p[ha]);
            x1 = std::max(x1, p[ha]);
            y0 = std::min(y0, p[va]);
            y1 = std::max(y1, p[va]);
        }
    const int left = 70, right = 20, top = 45, bottom = 55;
    const double plotW = o.width - left - right, plotH = o.height - top - bottom;
    // Equal aspect, a margin of 4% on the tighter side.
    const double scale =
        0.92 * std::min(plotW / std::max(x1 - x0, 1e-3), plotH / std::max(y1 - y0, 1e-3));
    const double cxw = 0.5 * (x0 + x1), cyw = 0.5 * (y0 + y1);
    auto toPixel = [&](double x, double y) {
        return cv::Point(static_cast<int>(std::lround(left + plotW / 2 + (x - cxw) * scale)),
                         static_cast<int>(std::lround(top + plotH / 2 - (y - cyw) * scale)));
    };
    // Grid and tick labels over the whole plot area.
    const double step = niceStep(std::max(plotW, plotH) / scale);
    const double wx0 = cxw - plotW / 2 / scale, wx1 = cxw + plotW / 2 / scale;
    const double wy0 = cyw - plotH / 2 / scale, wy1 = cyw + plotH / 2 / scale;
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    for (double x = std::ceil(wx0 / step) * step; x <= wx1; x += step) {
        const cv::Point a = toPixel(x, wy0), b = toPixel(x, wy1);
        cv::line(img, a, b, kGrid, 1);
        cv::putText(img, label(x, step), {a.x - 12, o.height - bottom + 18}, font, 0.4, kText, 1,
                    cv::LINE_AA);
    }
    for (double y = std::ceil(wy0 / step) * step; y <= wy1; y += step) {
        const cv::Point a = toPixel(wx0, y), b = toPixel(wx1, y);
        cv::line(img, a, b, kGrid, 1);
        cv::putText(img, label(y, step), {8, a.y + 4}, font, 0.4, kText, 1, cv::LINE_AA);
    }
    cv::rectangle(img, {left, top}, {o.width - right, o.height - bottom}, kText, 1);
    const char* names = "xyz";
    cv::putText(img, std::string(1, names[ha]) + " [m]",
                {left + static_cast<int>(plotW / 2) - 15, o.height - 10}, font, 0.5, kText, 1,
                cv::LINE_AA);
    cv::putText(img, std::string(1, names[va]) + " [m]", {8, top - 6}, font, 0.5, kText, 1,
                cv::LINE_AA);
    if (!o.title.empty()) cv::putText(img, o.title, {left, 28}, font, 0.6, kText, 1, cv::LINE_AA);

    auto polyline = [&](const std::vector<Eigen::Vector3d>& pts, const cv::Scalar& colour,
                        int thickness) {
        std::vector<cv::Point> px;
        for (const auto& p : pts) px.push_back(toPixel(p[ha], p[va]));
        if (px.size() >= 2) cv::polylines(img, px, false, colour, thickness, cv::LINE_AA);
        if (!px.empty()) cv::circle(img, px.front(), 5, colour, 2, cv::LINE_AA);
    };
    polyline(gt, kGroundTruth, 2);
    polyline(est, kEstimate, 2);

    // Legend in the top margin, right-aligned, clear of the data; scale bar
    // bottom right inside the frame.
    int lx = o.width - right - 430;
    for (const auto& [name, colour, shown] :
         {std::tuple{"ground truth", kGroundTruth, !gt.empty()},
          std::tuple{"estimate (aligned)", kEstimate, !est.empty()}}) {
        if (!shown) continue;
        cv::line(img, {lx, 24}, {lx + 25, 24}, colour, 2, cv::LINE_AA);
        cv::putText(img, name, {lx + 30, 28}, font, 0.45, kText, 1, cv::LINE_AA);
        lx += 180;
    }
    cv::putText(img, "o start", {lx, 28}, font, 0.45, kText, 1, cv::LINE_AA);
    const int barPx = static_cast<int>(std::lround(step * scale));
    const cv::Point b1(o.width - right - 15, o.height - bottom - 15), b0(b1.x - barPx, b1.y);
    cv::line(img, b0, b1, kText, 3);
    cv::putText(img, label(step, step) + " m", {b0.x, b0.y - 8}, font, 0.45, kText, 1, cv::LINE_AA);
    return img;
}

kpn::Status writeTrajectoryPlot(const std::string& pngPath, const std::vector<Eigen::Vector3d>& gt,
                                const std::vector<Eigen::Vector3d>& est,
                                const TrajectoryPlotOptions& o) {
    if (gt.empty() && est.empty()) return kpn::Error(pngPath + ": nothing to plot");
    const cv::Mat img = drawTrajectoryPlot(gt, est, o);
    bool ok = false;
    try {
        ok = cv::imwrite(pngPath, img);
    } catch (const cv::Exception&) {
        ok = false;
    }
    if (!ok) return kpn::Error(pngPath + ": cannot write the plot");
    return kpn::Status::success();
}

}  // namespace slam
