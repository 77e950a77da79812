#include "two_view_models.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace slam::detail {

namespace {

// 95 % chi-square quantiles: 1 dof (point to line) and 2 dof (point to point).
constexpr double kChi2OneDof = 3.841;
constexpr double kChi2TwoDof = 5.991;

}  // namespace

std::vector<Eigen::Vector2d> normalisePoints(const std::vector<Eigen::Vector2d>& pts,
                                             Eigen::Matrix3d& T) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Vector2d dev = Eigen::Vector2d::Zero();
    for (const auto& p : pts) dev += (p - mean).cwiseAbs();
    dev /= static_cast<double>(pts.size());
    const double sx = dev.x() > 0 ? 1.0 / dev.x() : 1.0;
    const double sy = dev.y() > 0 ? 1.0 / dev.y() : 1.0;
    std::vector<Eigen::Vector2d> out;
    out.reserve(pts.size());
    for (const auto& p : pts) out.emplace_back((p.x() - mean.x()) * sx, (p.y() - mean.y()) * sy);
    T << sx, 0, -mean.x() * sx, 0, sy, -mean.y() * sy, 0, 0, 1;
    return out;
}

Eigen::Matrix3d homographyDlt(const std::vector<Eigen::Vector2d>& p1,
                              const std::vector<Eigen::Vector2d>& p2, std::span<const int> set) {
    Eigen::MatrixXd A(2 * static_cast<Eigen::Index>(set.size()), 9);
    for (size_t k = 0; k < set.size(); ++k) {
        const Eigen::Vector2d& a = p1[static_cast<size_t>(set[k])];
        const Eigen::Vector2d& b = p2[static_cast<size_t>(set[k])];
        const int r = 2 * static_cast<int>(k);
        A.row(r) << 0, 0, 0, -a.x(), -a.y(), -1, b.y() * a.x(), b.y() * a.y(), b.y();
        A.row(r + 1) << a.x(), a.y(), 1, 0, 0, 0, -b.x() * a.x(), -b.x() * a.y(), -b.x();
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
    Eigen::Matrix3d H;
    H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
    return H;
}

Eigen::Matrix3d fundamentalEightPoint(const std::vector<Eigen::Vector2d>& p1,
                                      const std::vector<Eigen::Vector2d>& p2,
                                      std::span<const int> set) {
    Eigen::MatrixXd A(std::max<Eigen::Index>(static_cast<Eigen::Index>(set.size()), 9), 9);
    A.setZero();  // eight rows leave the ninth zero: same null space
    for (size_t k = 0; k < set.size(); ++k) {
        const Eigen::Vector2d& a = p1[static_cast<size_t>(set[k])];
        const Eigen::Vector2d& b = p2[static_cast<size_t>(set[k])];
        A.row(static_cast<int>(k)) << b.x() * a.x(), b.x() * a.y(), b.x(), b.y() * a.x(),
            b.y() * a.y(), b.y(), a.x(), a.y(), 1;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 9, 1> f = svd.matrixV().col(8);
    Eigen::Matrix3d F;
    F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
    // A fundamental matrix has rank 2: zero the smallest singular value.
    Eigen::JacobiSVD<Eigen::Matrix3d> svdF(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d s = svdF.singularValues();
    s(2) = 0;
    return svdF.matrixU() * s.asDiagonal() * svdF.matrixV().transpose();
}

double scoreHomography(const Eigen::Matrix3d& H21, const std::vector<Eigen::Vector2d>& p1,
                       const std::vector<Eigen::Vector2d>& p2, double sigma,
                       std::vector<char>& inliers) {
    const Eigen::Matrix3d H12 = H21.inverse();
    const double invSigma2 = 1.0 / (sigma * sigma);
    inliers.assign(p1.size(), 0);
    double score = 0.0;
    for (size_t i = 0; i < p1.size(); ++i) {
        bool in = true;
        // Transfer error in image 1 (x2 mapped back) and image 2 (x1 mapped forward).
        const Eigen::Vector3d x1in2 = H21 * p1[i].homogeneous();
        const Eigen::Vector3d x2in1 = H12 * p2[i].homogeneous();
        const double chi2in2 = (x1in2.hnormalized() - p2[i]).squaredNorm() * invSigma2;
        const double chi2in1 = (x2in1.hnormalized() - p1[i]).squaredNorm() * invSigma2;
        // NaN (point mapped to infinity) fails the comparison and counts as outlier.
        if (chi2in1 <= kChi2TwoDof)
            score += kChi2TwoDof - chi2in1;
        else
            in = false;
        if (chi2in2 <= kChi2TwoDof)
            score += kChi2TwoDof - chi2in2;
        else
            in = false;
        inliers[i] = in ? 1 : 0;
    }
    return score;
}

double scoreFundamental(const Eigen::Matrix3d& F21, const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, double sigma,
                        std::vector<char>& inliers) {
    const double invSigma2 = 1.0 / (sigma * sigma);
    inliers.assign(p1.size(), 0);
    double score = 0.0;
    for (size_t i = 0; i < p1.size(); ++i) {
        bool in = true;
        const Eigen::Vector3d x1 = p1[i].homogeneous();
        const Eigen::Vector3d x2 = p2[i].homogeneous();
        const Eigen::Vector3d l2 = F21 * x1;
        const Eigen::Vector3d l1 = F21.transpose() * x2;
        const double n2 = l2.dot(x2);
        const double n1 = l1.dot(x1);
        const double chi2in2 = n2 * n2 / (l2.x() * l2.x() + l2.y() * l2.y()) * invSigma2;
        const double chi2in1 = n1 * n1 / (l1.x() * l1.x() + l1.y() * l1.y()) * invSigma2;
        // Gate with the 1-dof quantile but score with the 2-dof one, so an F
        // inlier earns as much as an H inlier with the same residual and the
        // two scores compare (Mur-Artal et al. 2015, eq. 1).
        if (chi2in2 <= kChi2OneDof)
            score += kChi2TwoDof - chi2in2;
        else
            in = false;
        if (chi2in1 <= kChi2OneDof)
            score += kChi2TwoDof - chi2in1;
        else
            in = false;
        inliers[i] = in ? 1 : 0;
    }
    return score;
}

namespace {

template <typename Solver>
ModelFit findModel(const std::vector<Eigen::Vector2d>& p1, const std::vector<Eigen::Vector2d>& p2,
                   const std::vector<MinimalSet>& sets, Solver solve,
                   double (*score)(const Eigen::Matrix3d&, const std::vector<Eigen::Vector2d>&,
                                   const std::vector<Eigen::Vector2d>&, double, std::vector<char>&),
                   bool inverseTransposeDenormalise, double sigma) {
    Eigen::Matrix3d T1, T2;
    const std::vector<Eigen::Vector2d> n1 = normalisePoints(p1, T1);
    const std::vector<Eigen::Vector2d> n2 = normalisePoints(p2, T2);
    // H21 = T2^-1 Hn T1 ; F21 = T2^T Fn T1.
    const Eigen::Matrix3d left =
        inverseTransposeDenormalise ? T2.transpose() : Eigen::Matrix3d(T2.inverse());
    ModelFit best;
    best.inliers.assign(p1.size(), 0);
    std::vector<char> inliers;
    for (const MinimalSet& set : sets) {
        const Eigen::Matrix3d M = left * solve(n1, n2, set) * T1;
        if (!M.allFinite()) continue;
        const double s = score(M, p1, p2, sigma, inliers);
        if (s > best.score) {
            best.score = s;
            best.M21 = M;
            best.inliers = inliers;
        }
    }
    std::vector<int> inlierIndices;
    for (size_t i = 0; i < best.inliers.size(); ++i)
        if (best.inliers[i]) inlierIndices.push_back(static_cast<int>(i));
    if (inlierIndices.size() > 8) {
        const Eigen::Matrix3d M = left * solve(n1, n2, inlierIndices) * T1;
        if (M.allFinite()) {
            const double s = score(M, p1, p2, sigma, inliers);
            if (s > best.score) {
                best.score = s;
                best.M21 = M;
                best.inliers = inliers;
            }
        }
    }
    best.nInliers = 0;
    for (char c : best.inliers) best.nInliers += c ? 1 : 0;
    return best;
}

}  // namespace

ModelFit findHomography(const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, const std::vector<MinimalSet>& sets,
                        double sigma) {
    return findModel(p1, p2, sets, homographyDlt, scoreHomography, false, sigma);
}

ModelFit findFundamental(const std::vector<Eigen::Vector2d>& p1,
                         const std::vector<Eigen::Vector2d>& p2,
                         const std::vector<MinimalSet>& sets, double sigma) {
    return findModel(p1, p2, sets, fundamentalEightPoint, scoreFundamental, true, sigma);
}

}  // namespace slam::detail
