#include "slam/solve/pnp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace slam {

namespace {

constexpr int kMinimalSet = 4;  // AP3P: three points plus one to pick the root

SE3 toSE3(const cv::Mat& rvec, const cv::Mat& tvec) {
    cv::Mat Rcv;
    cv::Rodrigues(rvec, Rcv);
    Eigen::Matrix3d R;
    cv::cv2eigen(Rcv, R);
    return {R, Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2))};
}

void toRvecTvec(const SE3& T, cv::Mat& rvec, cv::Mat& tvec) {
    cv::Mat Rcv;
    cv::eigen2cv(T.rotationMatrix(), Rcv);
    cv::Rodrigues(Rcv, rvec);
    tvec =
        (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
}

std::vector<int> inliersOf(const SE3& Tcw, const std::vector<Eigen::Vector3d>& world,
                           const std::vector<Eigen::Vector2d>& px, const Eigen::Matrix3d& K,
                           double th2) {
    std::vector<int> in;
    for (size_t i = 0; i < world.size(); ++i) {
        const Eigen::Vector3d Xc = Tcw * world[i];
        if (!(Xc.z() > 0)) continue;
        const Eigen::Vector3d x = K * (Xc / Xc.z());
        if ((x.head<2>() - px[i]).squaredNorm() < th2) in.push_back(static_cast<int>(i));
    }
    return in;
}

bool solveSubset(const std::vector<Eigen::Vector3d>& world, const std::vector<Eigen::Vector2d>& px,
                 const std::vector<int>& subset, const cv::Mat& Kcv, SE3& Tcw) {
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    obj.reserve(subset.size());
    img.reserve(subset.size());
    for (int i : subset) {
        const auto k = static_cast<size_t>(i);
        obj.emplace_back(world[k].x(), world[k].y(), world[k].z());
        img.emplace_back(px[k].x(), px[k].y());
    }
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(obj, img, Kcv, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_AP3P))
        return false;
    if (!cv::checkRange(rvec) || !cv::checkRange(tvec)) return false;
    Tcw = toSE3(rvec, tvec);
    return true;
}

// LM refinement of all inliers from the RANSAC pose; starting from the
// minimal solution avoids EPnP's failure modes on few or planar points.
SE3 refineOnInliers(const std::vector<Eigen::Vector3d>& world,
                    const std::vector<Eigen::Vector2d>& px, const std::vector<int>& inliers,
                    const cv::Mat& Kcv, const SE3& start) {
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (int i : inliers) {
        const auto k = static_cast<size_t>(i);
        obj.emplace_back(world[k].x(), world[k].y(), world[k].z());
        img.emplace_back(px[k].x(), px[k].y());
    }
    cv::Mat rvec, tvec;
    toRvecTvec(start, rvec, tvec);
    cv::solvePnPRefineLM(obj, img, Kcv, cv::noArray(), rvec, tvec);
    if (!cv::checkRange(rvec) || !cv::checkRange(tvec)) return start;
    return toSE3(rvec, tvec);
}

}  // namespace

std::optional<PnpResult> solvePnpRansac(const std::vector<Eigen::Vector3d>& world,
                                        const std::vector<Eigen::Vector2d>& undistPx,
                                        const Eigen::Matrix3d& K, double reprojThresholdPx,
                                        int iterations, double confidence, uint64_t seed) {
    const size_t n = world.size();
    if (n < static_cast<size_t>(kMinimalSet) || undistPx.size() != n || reprojThresholdPx <= 0)
        return std::nullopt;
    cv::Mat Kcv;
    cv::eigen2cv(K, Kcv);
    const double th2 = reprojThresholdPx * reprojThresholdPx;
    const double logFail = std::log(1.0 - std::clamp(confidence, 0.0, 1.0 - 1e-12));

    std::mt19937_64 rng(seed);
    std::vector<int> pool(n);
    std::vector<int> subset(kMinimalSet);
    std::vector<int> bestInliers;
    SE3 bestPose;
    int needed = std::max(iterations, 1);
    for (int it = 0; it < needed; ++it) {
        for (size_t i = 0; i < n; ++i) pool[i] = static_cast<int>(i);
        size_t available = n;
        for (int& s : subset) {
            const auto k = static_cast<size_t>(rng() % available);
            s = pool[k];
            pool[k] = pool[--available];
        }
        SE3 T;
        if (!solveSubset(world, undistPx, subset, Kcv, T)) continue;
        std::vector<int> in = inliersOf(T, world, undistPx, K, th2);
        if (in.size() <= bestInliers.size()) continue;
        bestInliers = std::move(in);
        bestPose = T;
        // Standard adaptive bound: iterations for `confidence` of one
        // all-inlier draw at the current inlier ratio.
        const double w = static_cast<double>(bestInliers.size()) / static_cast<double>(n);
        const double denom = std::log(1.0 - std::pow(w, kMinimalSet));
        if (denom < 0) {
            const double bound = std::ceil(logFail / denom);
            if (bound < static_cast<double>(needed))
                needed = std::max(it + 1, static_cast<int>(bound));
        }
    }
    if (bestInliers.size() < static_cast<size_t>(kMinimalSet)) return std::nullopt;

    // Refine on the consensus set, then re-collect inliers once more with the
    // better pose and refine again: outliers close to the threshold of the
    // minimal-set pose are sorted out by the second pass.
    SE3 T = refineOnInliers(world, undistPx, bestInliers, Kcv, bestPose);
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<int> in = inliersOf(T, world, undistPx, K, th2);
        if (in.size() < static_cast<size_t>(kMinimalSet)) break;
        const bool same = in == bestInliers;
        bestInliers = std::move(in);
        if (same) break;
        T = refineOnInliers(world, undistPx, bestInliers, Kcv, T);
    }
    bestInliers = inliersOf(T, world, undistPx, K, th2);
    if (bestInliers.size() < static_cast<size_t>(kMinimalSet)) return std::nullopt;
    return PnpResult{T, std::move(bestInliers)};
}

}  // namespace slam
