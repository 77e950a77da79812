#include <algorithm>
#include <climits>
#include <cmath>

#include <Eigen/SVD>

#include "match/matcher_checks.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"

namespace slam {
namespace {

constexpr double kChi2OneDof = 3.84;  // 95 % for a point-to-line distance

// Epipole of view 2 (F12 e2 = 0), false when it lies at infinity (sideways
// motion), where no feature can be near it.
bool epipole(const Eigen::Matrix3d& F12, Eigen::Vector2d& e2) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F12, Eigen::ComputeFullV);
    const Eigen::Vector3d e = svd.matrixV().col(2);
    if (std::fabs(e.z()) <= 1e-12 * e.norm()) return false;
    e2 = e.head<2>() / e.z();
    return true;
}

}  // namespace

int searchForTriangulation(
    const std::vector<cv::KeyPoint>& kps1, const cv::Mat& desc1, const std::vector<char>& skip1,
    const std::vector<cv::KeyPoint>& kps2, const cv::Mat& desc2, const std::vector<char>& skip2,
    const FeatureGrid& grid2, const Eigen::Matrix3d& F12, const std::vector<float>& scaleFactors,
    const std::vector<float>& levelSigma2, std::vector<std::pair<size_t, size_t>>& pairs,
    const TriangulationSearchParams& params, const std::vector<std::vector<size_t>>* candidates) {
    constexpr const char* kWhere = "searchForTriangulation";
    pairs.clear();
    if (!detail::validFeatures(kWhere, kps1, desc1) ||
        !detail::validFeatures(kWhere, kps2, desc2) ||
        !detail::validMask(kWhere, "skip1", skip1, kps1.size()) ||
        !detail::validMask(kWhere, "skip2", skip2, kps2.size()))
        return 0;
    if (levelSigma2.empty() || scaleFactors.empty()) {
        KPN_LOG_ERROR("match") << kWhere << ": levelSigma2 and scaleFactors must not be empty";
        return 0;
    }
    if (candidates != nullptr && candidates->size() != kps1.size()) {
        KPN_LOG_ERROR("match") << kWhere << ": candidates has " << candidates->size()
                               << " lists, expected " << kps1.size();
        return 0;
    }

    Eigen::Vector2d e2 = Eigen::Vector2d::Zero();
    const bool hasEpipole = epipole(F12, e2);
    const float maxSigma2 = *std::max_element(levelSigma2.begin(), levelSigma2.end());
    const float band = std::sqrt(static_cast<float>(kChi2OneDof) * maxSigma2);
    std::vector<char> taken = skip2.empty() ? std::vector<char>(kps2.size(), 0) : skip2;
    RotationHistogram histogram;

    std::vector<size_t> pool;
    for (size_t i1 = 0; i1 < kps1.size(); ++i1) {
        if (!skip1.empty() && skip1[i1]) continue;
        const Eigen::Vector3d x1(kps1[i1].pt.x, kps1[i1].pt.y, 1.0);
        const Eigen::Vector3d line = F12.transpose() * x1;  // a x2 + b y2 + c = 0
        const double den = line.head<2>().squaredNorm();
        if (!(den > 0.0)) continue;

        if (candidates != nullptr) {
            pool = (*candidates)[i1];
            std::sort(pool.begin(), pool.end());
        } else {
            pool = grid2.featuresNearLine(line.cast<float>(), band);
        }
        const uint8_t* d1 = desc1.ptr<uint8_t>(static_cast<int>(i1));
        int bestDist = INT_MAX, secondDist = INT_MAX, bestIdx = -1;
        for (size_t i2 : pool) {
            if (i2 >= kps2.size() || taken[i2]) continue;
            const int dist = descriptorDistance(d1, desc2.ptr<uint8_t>(static_cast<int>(i2)));
            if (dist > params.thLow || dist >= secondDist) continue;
            const cv::KeyPoint& kp2 = kps2[i2];
            const Eigen::Vector2d x2(kp2.pt.x, kp2.pt.y);
            const float exclusion =
                params.epipoleExclusion2 * detail::levelValue(&scaleFactors, kp2.octave);
            if (hasEpipole && (x2 - e2).squaredNorm() < static_cast<double>(exclusion)) continue;
            const double num = line.x() * x2.x() + line.y() * x2.y() + line.z();
            const double sigma2 = static_cast<double>(detail::levelValue(&levelSigma2, kp2.octave));
            if (num * num / den >= kChi2OneDof * sigma2) continue;
            if (dist < bestDist) {
                secondDist = bestDist;
                bestDist = dist;
                bestIdx = static_cast<int>(i2);
            } else {
                secondDist = dist;
            }
        }
        if (bestIdx < 0) continue;
        if (params.nnRatio < 1.0f &&
            !(static_cast<float>(bestDist) < params.nnRatio * static_cast<float>(secondDist)))
            continue;
        const size_t i2 = static_cast<size_t>(bestIdx);
        taken[i2] = 1;
        if (params.checkOrientation)
            histogram.add(kps1[i1].angle - kps2[i2].angle, static_cast<int>(pairs.size()));
        pairs.emplace_back(i1, i2);
    }

    if (params.checkOrientation) {
        std::vector<char> drop(pairs.size(), 0);
        for (int k : histogram.rejected()) drop[static_cast<size_t>(k)] = 1;
        size_t kept = 0;
        for (size_t k = 0; k < pairs.size(); ++k)
            if (!drop[k]) pairs[kept++] = pairs[k];
        pairs.resize(kept);
    }
    return static_cast<int>(pairs.size());
}

}  // namespace slam
