#include "pixel_convert.h"

#include <cstring>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace slamd {

namespace {

kpn::Status checkSize(std::size_t bytes, int width, int height, int stride, int bpp, const char* fmt) {
    if (width <= 0 || height <= 0 || stride < width * bpp)
        return kpn::Error(std::string(fmt) + ": bad geometry " + std::to_string(width) + "x" +
                          std::to_string(height) + " stride " + std::to_string(stride));
    const std::size_t need = static_cast<std::size_t>(stride) * static_cast<std::size_t>(height - 1) +
                             static_cast<std::size_t>(width * bpp);
    if (bytes < need)
        return kpn::Error(std::string(fmt) + ": buffer holds " + std::to_string(bytes) + " bytes, " +
                          std::to_string(width) + "x" + std::to_string(height) + " needs " + std::to_string(need));
    return {};
}

}  // namespace

kpn::Result<cv::Mat> grayFromGrey(const uint8_t* data, std::size_t bytes, int width, int height, int stride) {
    if (auto st = checkSize(bytes, width, height, stride, 1, "GREY"); !st) return st.error();
    cv::Mat out(height, width, CV_8UC1);
    for (int y = 0; y < height; ++y)
        std::memcpy(out.ptr<uint8_t>(y), data + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride),
                    static_cast<std::size_t>(width));
    return out;
}

kpn::Result<cv::Mat> grayFromYuyv(const uint8_t* data, std::size_t bytes, int width, int height, int stride) {
    if (auto st = checkSize(bytes, width, height, stride, 2, "YUYV"); !st) return st.error();
    cv::Mat out(height, width, CV_8UC1);
    for (int y = 0; y < height; ++y) {
        const uint8_t* row = data + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride);
        uint8_t* dst = out.ptr<uint8_t>(y);
        for (int x = 0; x < width; ++x) dst[x] = row[2 * x];
    }
    return out;
}

kpn::Result<cv::Mat> grayFromMjpeg(const uint8_t* data, std::size_t bytes, int width, int height) {
    if (bytes < 4 || data[0] != 0xFF || data[1] != 0xD8)
        return kpn::Error("MJPEG: buffer of " + std::to_string(bytes) + " bytes is not a JPEG (no SOI marker)");
    // imdecode copies from a Mat header; wrap the driver buffer without a copy.
    const cv::Mat raw(1, static_cast<int>(bytes), CV_8UC1, const_cast<uint8_t*>(data));
    cv::Mat out;
    try {
        out = cv::imdecode(raw, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
        return kpn::Error(std::string("MJPEG: decode failed: ") + e.what());
    }
    if (out.empty()) return kpn::Error("MJPEG: corrupt JPEG of " + std::to_string(bytes) + " bytes");
    if (out.cols != width || out.rows != height)
        return kpn::Error("MJPEG: decoded " + std::to_string(out.cols) + "x" + std::to_string(out.rows) +
                          ", negotiated " + std::to_string(width) + "x" + std::to_string(height));
    return out;
}

}  // namespace slamd
