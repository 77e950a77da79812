#include "two_view_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "slam/solve/triangulation.h"

namespace slam::detail {

namespace {

// Rays closer than ~0.36 degrees count as parallel: their triangulated depth
// is unreliable, so they neither prove nor refute a hypothesis' cheirality.
constexpr double kParallelCosine = 0.99998;
// Index of the parallax reported: the 50th largest, robust to a few lucky
// points while not requiring most of the scene to have high parallax.
constexpr size_t kParallaxRank = 50;

// Projection error that, unlike reprojectionError2(), also accepts points
// behind the camera: a near-parallel pair may triangulate behind both views
// while still lying on both rays, and such far points count as consistent.
double rayError2(const Eigen::Vector3d& Xc, const Eigen::Vector2d& uv, const Eigen::Matrix3d& K) {
    if (Xc.z() == 0.0) return std::numeric_limits<double>::infinity();
    const Eigen::Vector3d x = K * (Xc / Xc.z());
    return (x.head<2>() - uv).squaredNorm();
}

}  // namespace

std::vector<MotionHypothesis> decomposeHomography(const Eigen::Matrix3d& H21,
                                                  const Eigen::Matrix3d& K) {
    const Eigen::Matrix3d A = K.inverse() * H21 * K;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d U = svd.matrixU();
    const Eigen::Matrix3d V = svd.matrixV();
    const double s = U.determinant() * V.determinant();
    const double d1 = svd.singularValues()(0);
    const double d2 = svd.singularValues()(1);
    const double d3 = svd.singularValues()(2);
    if (d1 / d2 < 1.00001 || d2 / d3 < 1.00001) return {};

    const double a1 = d1 * d1, a2 = d2 * d2, a3 = d3 * d3;
    const double x1 = std::sqrt((a1 - a2) / (a1 - a3));
    const double x3 = std::sqrt((a2 - a3) / (a1 - a3));
    const double e1[4] = {1, 1, -1, -1};
    const double e3[4] = {1, -1, 1, -1};

    std::vector<MotionHypothesis> out;
    out.reserve(8);
    // d' = +d2: rotation about the second axis by theta.
    const double sinTheta = std::sqrt((a1 - a2) * (a2 - a3)) / ((d1 + d3) * d2);
    const double cosTheta = (a2 + d1 * d3) / ((d1 + d3) * d2);
    for (int k = 0; k < 4; ++k) {
        const double st = e1[k] * e3[k] * sinTheta;
        Eigen::Matrix3d Rp;
        Rp << cosTheta, 0, -st, 0, 1, 0, st, 0, cosTheta;
        const Eigen::Vector3d tp = Eigen::Vector3d(e1[k] * x1, 0, -e3[k] * x3) * (d1 - d3);
        out.push_back({s * U * Rp * V.transpose(), (U * tp).normalized()});
    }
    // d' = -d2: a reflection-like rotation by phi.
    const double sinPhi = std::sqrt((a1 - a2) * (a2 - a3)) / ((d1 - d3) * d2);
    const double cosPhi = (d1 * d3 - a2) / ((d1 - d3) * d2);
    for (int k = 0; k < 4; ++k) {
        const double sp = e1[k] * e3[k] * sinPhi;
        Eigen::Matrix3d Rp;
        Rp << cosPhi, 0, sp, 0, -1, 0, sp, 0, -cosPhi;
        const Eigen::Vector3d tp = Eigen::Vector3d(e1[k] * x1, 0, e3[k] * x3) * (d1 + d3);
        out.push_back({s * U * Rp * V.transpose(), (U * tp).normalized()});
    }
    return out;
}

std::vector<MotionHypothesis> decomposeEssential(const Eigen::Matrix3d& E21) {
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(E21, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d U = svd.matrixU();
    const Eigen::Matrix3d V = svd.matrixV();
    const Eigen::Vector3d t = U.col(2).normalized();
    Eigen::Matrix3d W;
    W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    Eigen::Matrix3d R1 = U * W * V.transpose();
    Eigen::Matrix3d R2 = U * W.transpose() * V.transpose();
    if (R1.determinant() < 0) R1 = -R1;
    if (R2.determinant() < 0) R2 = -R2;
    return {{R1, t}, {R2, t}, {R1, -t}, {R2, -t}};
}

MotionCheck checkMotion(const MotionHypothesis& motion, const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, const std::vector<char>& inliers,
                        const Eigen::Matrix3d& K, double th2) {
    MotionCheck check;
    check.points.assign(p1.size(), Eigen::Vector3d::Zero());
    check.triangulated.assign(p1.size(), 0);

    const SE3 T21(motion.R21, motion.t21);
    const ProjectionMatrix P1 = projectionMatrix(K, SE3());
    const ProjectionMatrix P2 = projectionMatrix(K, T21);
    const Eigen::Vector3d O1 = Eigen::Vector3d::Zero();
    const Eigen::Vector3d O2 = T21.centre();

    std::vector<double> cosines;
    cosines.reserve(p1.size());
    for (size_t i = 0; i < p1.size(); ++i) {
        if (!inliers[i]) continue;
        const std::optional<Eigen::Vector3d> X = triangulateLinear(P1, P2, p1[i], p2[i]);
        if (!X) continue;
        const double cosParallax = parallaxCosine(*X, O1, O2);
        const Eigen::Vector3d X2 = T21 * *X;
        if (X->z() <= 0 && cosParallax < kParallelCosine) continue;
        if (X2.z() <= 0 && cosParallax < kParallelCosine) continue;
        if (rayError2(*X, p1[i], K) > th2) continue;
        if (rayError2(X2, p2[i], K) > th2) continue;
        cosines.push_back(cosParallax);
        ++check.nGood;
        check.points[i] = *X;
        if (cosParallax < kParallelCosine) check.triangulated[i] = 1;
    }
    if (!cosines.empty()) {
        std::sort(cosines.begin(), cosines.end());
        const size_t idx = std::min(kParallaxRank, cosines.size() - 1);
        check.parallaxDeg = std::acos(std::clamp(cosines[idx], -1.0, 1.0)) * 180.0 / M_PI;
    }
    return check;
}

}  // namespace slam::detail
