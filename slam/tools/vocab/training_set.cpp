#include "training_set.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "kpn/log.h"
#include "slam/feature/orb_extractor.h"
#include "synthetic_image_generator.h"

namespace slam::tools {

namespace fs = std::filesystem;

kpn::Result<std::vector<std::string>> listImages(const std::string& folder) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return kpn::Error(folder + ": not a folder");
    static const std::vector<std::string> kExtensions = {".png", ".jpg", ".jpeg", ".pgm",
                                                         ".ppm", ".bmp", ".tif",  ".tiff"};
    std::vector<std::string> paths;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        std::string ext = it->path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end())
            paths.push_back(it->path().string());
    }
    if (ec) return kpn::Error(folder + ": cannot list: " + ec.message());
    std::sort(paths.begin(), paths.end());
    return paths;
}

kpn::Result<std::string> aslImageFolder(const std::string& sequence) {
    std::error_code ec;
    for (const char* sub : {"mav0/cam0/data", "cam0/data"}) {
        const fs::path p = fs::path(sequence) / sub;
        if (fs::is_directory(p, ec)) return p.string();
    }
    return kpn::Error(sequence + ": not an ASL sequence (expected mav0/cam0/data or cam0/data)");
}

namespace {

// The tracker's own extractor, so the words describe exactly the features
// the SLAM will look up.
cv::Mat extract(const OrbExtractor& orb, const cv::Mat& gray) {
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    orb.extract(gray, keypoints, descriptors);
    return descriptors;
}

}  // namespace

TrainingSet::TrainingSet(const TrainingSetOptions& options) : options_(options) {}

kpn::Result<std::vector<std::string>> TrainingSet::imagePaths() const {
    std::vector<std::string> folders = options_.imageFolders;
    for (const std::string& seq : options_.aslSequences) {
        auto folder = aslImageFolder(seq);
        if (!folder) return folder.error();
        folders.push_back(*folder);
    }
    std::vector<std::string> paths;
    for (const std::string& folder : folders) {
        auto images = listImages(folder);
        if (!images) return images.error();
        if (images->empty()) return kpn::Error(folder + ": no image files");
        for (std::size_t i = 0; i < images->size(); i += static_cast<std::size_t>(options_.every))
            paths.push_back((*images)[i]);
    }
    return paths;
}

kpn::Result<std::vector<cv::Mat>> TrainingSet::descriptors() const {
    auto paths = imagePaths();
    if (!paths) return paths.error();
    OrbParams params;
    params.nFeatures = options_.featuresPerImage;
    const OrbExtractor orb(params);
    std::vector<cv::Mat> out;
    for (const std::string& path : *paths) {
        const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (gray.empty()) return kpn::Error(path + ": cannot read as an image");
        out.push_back(extract(orb, gray));
    }
    const SyntheticImageGenerator generator(options_.syntheticWidth, options_.syntheticHeight);
    for (int i = 0; i < options_.syntheticCount; ++i) {
        out.push_back(
            extract(orb, generator.generate(options_.seed + static_cast<std::uint64_t>(i))));
        if ((i + 1) % 100 == 0)
            KPN_LOG_INFO("slam-vocab")
                << "synthetic images: " << (i + 1) << "/" << options_.syntheticCount;
    }
    return out;
}

std::string TrainingSet::summary(std::size_t imageFiles) const {
    std::string s;
    if (imageFiles > 0) {
        s += std::to_string(imageFiles) + " image files";
        if (options_.every > 1) s += " (every " + std::to_string(options_.every) + ")";
    }
    if (options_.syntheticCount > 0) {
        if (!s.empty()) s += " + ";
        s += std::to_string(options_.syntheticCount) + " synthetic images " +
             std::to_string(options_.syntheticWidth) + "x" +
             std::to_string(options_.syntheticHeight) + " (seeds " + std::to_string(options_.seed) +
             "..)";
    }
    return s + ", up to " + std::to_string(options_.featuresPerImage) +
           " ORB features each (slam::OrbExtractor, ORB-SLAM2 pyramid)";
}

}  // namespace slam::tools
