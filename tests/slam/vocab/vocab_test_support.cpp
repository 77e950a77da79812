#include "vocab_test_support.h"

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/feature/orb_extractor.h"
#include "synthetic_image_generator.h"

namespace slam::testing {

cv::Mat syntheticImage(std::uint64_t seed, int width, int height) {
    return tools::SyntheticImageGenerator(width, height).generate(seed);
}

OrbFeatures orbFeatures(const cv::Mat& gray, int features) {
    OrbFeatures f;
    OrbParams params;
    params.nFeatures = features;
    OrbExtractor(params).extract(gray, f.keypoints, f.descriptors);
    return f;
}

cv::Mat mildHomography(int width, int height) {
    const double a = 4.0 * CV_PI / 180.0, s = 1.05;
    const double cx = width / 2.0, cy = height / 2.0;
    cv::Mat toCentre = (cv::Mat_<double>(3, 3) << 1, 0, -cx, 0, 1, -cy, 0, 0, 1);
    cv::Mat back = (cv::Mat_<double>(3, 3) << 1, 0, cx + 12, 0, 1, cy - 8, 0, 0, 1);
    cv::Mat rotScale = (cv::Mat_<double>(3, 3) << s * std::cos(a), -s * std::sin(a), 0,
                        s * std::sin(a), s * std::cos(a), 0, 0.00004, -0.00003, 1);
    cv::Mat shear = (cv::Mat_<double>(3, 3) << 1, 0.03, 0, 0, 1, 0, 0, 0, 1);
    return back * shear * rotScale * toCentre;
}

cv::Mat warp(const cv::Mat& image, const cv::Mat& homography) {
    cv::Mat out;
    // A constant border: reflected content would hold features with no true
    // counterpart in the original.
    cv::warpPerspective(image, out, homography, image.size(), cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT);
    return out;
}

std::string shippedVocabularyPath() {
    const char* root = std::getenv("KPNSLAM_SOURCE_DIR");
    return std::string(root ? root : KPNSLAM_SOURCE_DIR) + "/config/vocab/orb_vocab.kvoc";
}

std::string scratchPath(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "kpnslam_vocab_tests";
    std::filesystem::create_directories(dir);
    return (dir / (std::string(info->test_suite_name()) + "_" + info->name() + "_" + name))
        .string();
}

}  // namespace slam::testing
