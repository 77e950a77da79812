#pragma once
// Where training descriptors come from: image folders, ASL (EuRoC-layout)
// sequences and procedural images, each image reduced to its ORB
// descriptors (slam::OrbExtractor with ORB-SLAM2's defaults). Errors name the folder or image that
// failed. Not thread-safe (single-owner; used by the tool's main).

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slam::tools {

struct TrainingSetOptions {
    std::vector<std::string> imageFolders;  // every image file, sorted by name
    std::vector<std::string> aslSequences;  // <seq>/mav0/cam0/data or <seq>/cam0/data
    int every = 1;                          // keep every Nth image of each folder
    int syntheticCount = 0;
    int syntheticWidth = 640;
    int syntheticHeight = 480;
    std::uint64_t seed = 1;
    int featuresPerImage = 1000;
};

class TrainingSet {
public:
    explicit TrainingSet(const TrainingSetOptions& options);

    // Image paths of the folders and sequences, after `every`.
    kpn::Result<std::vector<std::string>> imagePaths() const;

    // One descriptor matrix per image (folders first, then synthetic).
    kpn::Result<std::vector<cv::Mat>> descriptors() const;

    // What the set holds, for the vocabulary's description.
    std::string summary(std::size_t imageFiles) const;

private:
    TrainingSetOptions options_;
};

// Lists the image files of a folder (png, jpg, jpeg, pgm, ppm, bmp, tif,
// tiff), sorted by name.
kpn::Result<std::vector<std::string>> listImages(const std::string& folder);

// The cam0 image folder of an ASL sequence.
kpn::Result<std::string> aslImageFolder(const std::string& sequence);

}  // namespace slam::tools
