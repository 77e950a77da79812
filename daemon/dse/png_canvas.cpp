#include "dse/png_canvas.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace dse {

namespace {

bool parseColour(const std::string& c, cv::Scalar* out) {
    if (c.size() != 7 || c[0] != '#') return false;
    const int v = std::stoi(c.substr(1), nullptr, 16);
    *out = cv::Scalar(v & 0xFF, (v >> 8) & 0xFF, (v >> 16) & 0xFF);  // BGR
    return true;
}

cv::Point pt(double x, double y) { return {cvRound(x), cvRound(y)}; }

}  // namespace

PngCanvas::PngCanvas(int width, int height)
    : image_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)) {}

void PngCanvas::line(double x1, double y1, double x2, double y2, const std::string& stroke,
                     double width, const std::string&) {
    cv::Scalar c;
    if (parseColour(stroke, &c))
        cv::line(image_, pt(x1, y1), pt(x2, y2), c, std::max(1, cvRound(width)), cv::LINE_AA);
}

void PngCanvas::rect(double x, double y, double w, double h, const std::string& fill,
                     const std::string& stroke, double opacity) {
    cv::Scalar c;
    const cv::Rect r(pt(x, y), pt(x + w, y + h));
    if (parseColour(fill, &c)) {
        cv::Mat overlay = image_.clone();
        cv::rectangle(overlay, r, c, cv::FILLED);
        cv::addWeighted(overlay, opacity, image_, 1.0 - opacity, 0.0, image_);
    }
    if (parseColour(stroke, &c)) cv::rectangle(image_, r, c, 1, cv::LINE_AA);
}

void PngCanvas::circle(double cx, double cy, double r, const std::string& fill,
                       const std::string& stroke) {
    cv::Scalar c;
    if (parseColour(fill, &c)) cv::circle(image_, pt(cx, cy), cvRound(r), c, cv::FILLED, cv::LINE_AA);
    if (parseColour(stroke, &c)) cv::circle(image_, pt(cx, cy), cvRound(r), c, 2, cv::LINE_AA);
}

void PngCanvas::polyline(const std::vector<std::pair<double, double>>& points,
                         const std::string& stroke, double width) {
    for (size_t i = 1; i < points.size(); ++i)
        line(points[i - 1].first, points[i - 1].second, points[i].first, points[i].second, stroke,
             width);
}

void PngCanvas::text(double x, double y, const std::string& s, double size,
                     const std::string& anchor, double rotate) {
    const double scale = size / 24.0;
    int baseline = 0;
    const cv::Size ts = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const double shift = anchor == "middle" ? ts.width / 2.0 : anchor == "end" ? ts.width : 0.0;
    if (rotate == 0.0) {
        cv::putText(image_, s, pt(x - shift, y), cv::FONT_HERSHEY_SIMPLEX, scale,
                    cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        return;
    }
    // Vertical label: draw horizontally into a patch, rotate it, paste it.
    cv::Mat patch(ts.height + baseline + 2, ts.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(patch, s, {1, ts.height}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(patch, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Rect dst(cvRound(x - rotated.cols / 2.0), cvRound(y - rotated.rows / 2.0),
                       rotated.cols, rotated.rows);
    if ((dst & cv::Rect(0, 0, image_.cols, image_.rows)) == dst) rotated.copyTo(image_(dst));
}

kpn::Status PngCanvas::save(const std::string& path) const {
    try {
        if (!cv::imwrite(path, image_)) return kpn::Error(path + ": cannot write PNG");
    } catch (const cv::Exception& e) {
        return kpn::Error(path + ": cannot write PNG: " + e.what());
    }
    return kpn::Status::success();
}

}  // namespace dse
