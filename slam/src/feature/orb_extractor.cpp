#include "slam/feature/orb_extractor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "feature/grid_fast.h"
#include "feature/orb_descriptor.h"
#include "feature/quadtree.h"
#include "slam/feature/pyramid_geometry.h"
#include "kpn/log.h"

namespace slam {
namespace {

constexpr int kMaxLevels = 32;

OrbParams sanitize(const OrbParams& in) {
    OrbParams p = in;
    p.nFeatures = std::max(1, p.nFeatures);
    p.nLevels = std::clamp(p.nLevels, 1, kMaxLevels);
    if (!(p.scaleFactor > 1.0f)) p.scaleFactor = p.nLevels == 1 ? 1.0f : 1.2f;
    p.iniThFAST = std::clamp(p.iniThFAST, 1, 254);
    p.minThFAST = std::clamp(p.minThFAST, 1, p.iniThFAST);
    if (p.nFeatures != in.nFeatures || p.nLevels != in.nLevels || p.scaleFactor != in.scaleFactor ||
        p.iniThFAST != in.iniThFAST || p.minThFAST != in.minThFAST) {
        KPN_LOG_WARN("orb") << "invalid ORB parameters (nFeatures " << in.nFeatures
                            << ", scaleFactor " << in.scaleFactor << ", nLevels " << in.nLevels
                            << ", iniThFAST " << in.iniThFAST << ", minThFAST " << in.minThFAST
                            << ") clamped to (" << p.nFeatures << ", " << p.scaleFactor << ", "
                            << p.nLevels << ", " << p.iniThFAST << ", " << p.minThFAST << ")";
    }
    return p;
}

// Geometric quota: level l gets N (1 - q) / (1 - q^n) q^l features with
// q = 1 / scaleFactor, i.e. proportional to its image side; the coarsest
// level takes what rounding left.
std::vector<int> quotaPerLevel(const OrbParams& p) {
    std::vector<int> quota(static_cast<size_t>(p.nLevels), 0);
    if (p.nLevels == 1) {
        quota[0] = p.nFeatures;
        return quota;
    }
    const double q = 1.0 / static_cast<double>(p.scaleFactor);
    double desired = p.nFeatures * (1.0 - q) / (1.0 - std::pow(q, p.nLevels));
    int sum = 0;
    for (int l = 0; l + 1 < p.nLevels; ++l) {
        quota[static_cast<size_t>(l)] = static_cast<int>(std::lround(desired));
        sum += quota[static_cast<size_t>(l)];
        desired *= q;
    }
    quota.back() = std::max(p.nFeatures - sum, 0);
    return quota;
}

}  // namespace

OrbExtractor::OrbExtractor(const OrbParams& params)
    : params_(sanitize(params)),
      perLevel_(quotaPerLevel(params_)),
      descriptor_(std::make_unique<const OrbDescriptor>()) {
    const size_t n = static_cast<size_t>(params_.nLevels);
    scale_.resize(n);
    invScale_.resize(n);
    sigma2_.resize(n);
    invSigma2_.resize(n);
    scale_[0] = 1.0f;
    for (size_t l = 1; l < n; ++l) scale_[l] = scale_[l - 1] * params_.scaleFactor;
    for (size_t l = 0; l < n; ++l) {
        invScale_[l] = 1.0f / scale_[l];
        sigma2_[l] = scale_[l] * scale_[l];
        invSigma2_[l] = 1.0f / sigma2_[l];
    }
}

OrbExtractor::~OrbExtractor() = default;
OrbExtractor::OrbExtractor(OrbExtractor&&) noexcept = default;
OrbExtractor& OrbExtractor::operator=(OrbExtractor&&) noexcept = default;

void OrbExtractor::buildPyramid(const cv::Mat& gray, std::vector<cv::Mat>& pyramid) const {
    pyramid.resize(scale_.size());
    pyramid[0] = gray;
    for (size_t l = 1; l < pyramid.size(); ++l) {
        const cv::Size size(pyramidLevelExtent(gray.cols, invScale_[l]), pyramidLevelExtent(gray.rows, invScale_[l]));
        if (size.width < 1 || size.height < 1) {
            pyramid[l] = cv::Mat();
            continue;
        }
        cv::resize(pyramid[l - 1], pyramid[l], size, 0, 0, cv::INTER_LINEAR);
    }
}

void OrbExtractor::extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints,
                           cv::Mat& descriptors) const {
    keypoints.clear();
    if (gray.empty() || gray.type() != CV_8UC1) {
        descriptors.create(0, kDescriptorBytes, CV_8U);
        return;
    }
    std::vector<cv::Mat> pyramid;
    buildPyramid(gray, pyramid);

    std::vector<std::vector<cv::KeyPoint>> perLevel(pyramid.size());
    size_t total = 0;
    const GridFastParams fast{kEdge, kCellSize, params_.iniThFAST, params_.minThFAST};
    for (size_t l = 0; l < pyramid.size(); ++l) {
        const cv::Mat& image = pyramid[l];
        if (image.empty()) continue;
        std::vector<cv::KeyPoint> corners = detectGridFast(image, fast);
        const cv::Rect2f region(static_cast<float>(kEdge), static_cast<float>(kEdge),
                                static_cast<float>(image.cols - 2 * kEdge),
                                static_cast<float>(image.rows - 2 * kEdge));
        for (int i : distributeQuadtree(corners, region, perLevel_[l]))
            perLevel[l].push_back(corners[static_cast<size_t>(i)]);
        total += perLevel[l].size();
    }

    keypoints.reserve(total);
    descriptors.create(static_cast<int>(total), kDescriptorBytes, CV_8U);
    cv::Mat blurred;
    int row = 0;
    for (size_t l = 0; l < pyramid.size(); ++l) {
        if (perLevel[l].empty()) continue;
        const cv::Mat& image = pyramid[l];
        // BRIEF tests on single pixels are noise-sensitive; ORB-SLAM2 blurs
        // the level with a 7x7, sigma 2 Gaussian before sampling. Isolated
        // border: level 0 may be a view into a larger image, whose pixels
        // outside the view must not leak in.
        cv::GaussianBlur(image, blurred, cv::Size(7, 7), 2, 2,
                         cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED);
        const float scale = scale_[l];
        // Keypoints where the level's pixels lie in the image
        // (pyramidLevelToImage). ORB-SLAM2's x * 1.2^l puts features of
        // level 7 up to 1.3 px up and left of where they are (W0 / Wl also
        // differs from 1.2^l by the rounding of level sizes), a bias that
        // changes with the level a point is seen at. Measured, RANSAC seeds
        // 0-3: room_short ATE 0.0087 -> 0.0055 m, MH05 segment 0.0345 ->
        // 0.0303 m (every seed better); KITTI-200 0.936 -> 1.034 m (8 seeds:
        // 0.929 -> 1.063, 7 of them worse), the same bow of scale drift a
        // little deeper (docs/accuracy.md).
        for (cv::KeyPoint kp : perLevel[l]) {
            const int x = static_cast<int>(kp.pt.x), y = static_cast<int>(kp.pt.y);
            kp.angle = descriptor_->orientation(image, x, y);
            descriptor_->describe(blurred, x, y, kp.angle, descriptors.ptr<uint8_t>(row++));
            kp.octave = static_cast<int>(l);
            kp.size = static_cast<float>(kPatchSize) * scale;
            kp.pt.x = pyramidLevelToImage(kp.pt.x, gray.cols, image.cols);
            kp.pt.y = pyramidLevelToImage(kp.pt.y, gray.rows, image.rows);
            keypoints.push_back(kp);
        }
    }
}

}  // namespace slam
