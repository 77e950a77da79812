#pragma once
// Private to two_view.cpp: homography and fundamental matrix estimation over
// precomputed minimal sets, scored with the symmetric-transfer chi-square
// score of Mur-Artal et al. (2015, section IV). Reentrant; the two model
// searches share only const inputs so they run on separate threads.

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace slam::detail {

using MinimalSet = std::array<int, 8>;

struct ModelFit {
    Eigen::Matrix3d M21 = Eigen::Matrix3d::Zero();  // H21 (x2 ~ H21 x1) or F21 (x2^T F21 x1 = 0)
    double score = 0.0;
    std::vector<char> inliers;  // per matched pair
    int nInliers = 0;
};

// Hartley normalisation: zero mean, unit mean absolute deviation per axis.
// T maps the input points to the returned ones.
std::vector<Eigen::Vector2d> normalisePoints(const std::vector<Eigen::Vector2d>& pts,
                                             Eigen::Matrix3d& T);

// Least-squares solvers on normalised points over the selected pairs (8 for
// a minimal set, all inliers for the final refit); both return Hn / Fn in
// the normalised frames.
Eigen::Matrix3d homographyDlt(const std::vector<Eigen::Vector2d>& p1,
                              const std::vector<Eigen::Vector2d>& p2, std::span<const int> set);
Eigen::Matrix3d fundamentalEightPoint(const std::vector<Eigen::Vector2d>& p1,
                                      const std::vector<Eigen::Vector2d>& p2,
                                      std::span<const int> set);

double scoreHomography(const Eigen::Matrix3d& H21, const std::vector<Eigen::Vector2d>& p1,
                       const std::vector<Eigen::Vector2d>& p2, double sigma,
                       std::vector<char>& inliers);
double scoreFundamental(const Eigen::Matrix3d& F21, const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, double sigma,
                        std::vector<char>& inliers);

// RANSAC over the given sets; the best-scoring model wins, ties keep the
// earlier set, so the result is a pure function of the inputs. The winner
// is then refitted on all its inliers and the refit kept if it scores higher.
ModelFit findHomography(const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, const std::vector<MinimalSet>& sets,
                        double sigma);
ModelFit findFundamental(const std::vector<Eigen::Vector2d>& p1,
                         const std::vector<Eigen::Vector2d>& p2,
                         const std::vector<MinimalSet>& sets, double sigma);

}  // namespace slam::detail
