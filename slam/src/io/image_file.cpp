#include "image_file.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

namespace slam::detail {

kpn::Result<cv::Mat> readGrayImage(const std::string& path, int width, int height) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return kpn::Error(path + ": image file missing");
    cv::Mat img;
    try {
        img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
        return kpn::Error(path + ": cannot decode image: " + e.what());
    }
    if (img.empty()) return kpn::Error(path + ": cannot decode image");
    if (img.cols != width || img.rows != height)
        return kpn::Error(path + ": image is " + std::to_string(img.cols) + "x" +
                          std::to_string(img.rows) + ", calibration expects " +
                          std::to_string(width) + "x" + std::to_string(height));
    return img;
}

}  // namespace slam::detail
