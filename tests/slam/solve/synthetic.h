#pragma once
// Synthetic geometry with exact ground truth for the solver tests: a
// 640x480 pinhole camera, seeded point clouds and noisy projections.

#include <cstdint>
#include <ctime>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/types.hpp>

#include "slam/geometry/se3.h"

namespace slam::test {

inline Eigen::Matrix3d intrinsics() {
    Eigen::Matrix3d K;
    K << 500, 0, 320, 0, 500, 240, 0, 0, 1;
    return K;
}

inline Eigen::Vector2d project(const Eigen::Matrix3d& K, const Eigen::Vector3d& Xc) {
    return (K * (Xc / Xc.z())).head<2>();
}

inline bool inImage(const Eigen::Vector2d& uv) {
    return uv.x() >= 0 && uv.x() < 640 && uv.y() >= 0 && uv.y() < 480;
}

// Points seen by the identity camera: pixel uniform over the image, depth in
// [zmin, zmax].
inline std::vector<Eigen::Vector3d> pointsInView(std::mt19937_64& rng, int n, double zmin,
                                                 double zmax) {
    std::uniform_real_distribution<double> u(0, 640), v(0, 480), z(zmin, zmax);
    const Eigen::Matrix3d Kinv = intrinsics().inverse();
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i) {
        const double d = z(rng);
        pts.push_back(Kinv * Eigen::Vector3d(u(rng), v(rng), 1.0) * d);
    }
    return pts;
}

inline SE3 pose(double rx, double ry, double rz, const Eigen::Vector3d& t) {
    const Eigen::Quaterniond q = Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ());
    return {q, t};
}

inline double rotationErrorDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
    return Eigen::AngleAxisd(A.transpose() * B).angle() * 180.0 / M_PI;
}

inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// Two views of `points` (frame-1 coordinates) with pixel noise; features
// outside either image are dropped. outlierRatio of the surviving matches
// are re-pointed to a random pixel in view 2.
struct TwoViews {
    std::vector<cv::Point2f> kps1, kps2;
    std::vector<int> matches12;
    std::vector<Eigen::Vector3d> truth;  // per frame-1 feature
    std::vector<char> outlier;           // per frame-1 feature
};

inline TwoViews makeTwoViews(std::mt19937_64& rng, const std::vector<Eigen::Vector3d>& points,
                             const SE3& T21, double noisePx, double outlierRatio) {
    const Eigen::Matrix3d K = intrinsics();
    std::normal_distribution<double> noise(0.0, noisePx);
    std::uniform_real_distribution<double> unit(0.0, 1.0), u(0, 640), v(0, 480);
    TwoViews tv;
    for (const Eigen::Vector3d& X : points) {
        const Eigen::Vector3d X2 = T21 * X;
        if (X.z() <= 0 || X2.z() <= 0) continue;
        const Eigen::Vector2d a = project(K, X);
        Eigen::Vector2d b = project(K, X2);
        if (!inImage(a) || !inImage(b)) continue;
        const bool out = unit(rng) < outlierRatio;
        if (out) b = Eigen::Vector2d(u(rng), v(rng));
        tv.kps1.emplace_back(static_cast<float>(a.x() + noise(rng)),
                             static_cast<float>(a.y() + noise(rng)));
        tv.kps2.emplace_back(static_cast<float>(b.x() + noise(rng)),
                             static_cast<float>(b.y() + noise(rng)));
        tv.matches12.push_back(static_cast<int>(tv.kps2.size()) - 1);
        tv.truth.push_back(X);
        tv.outlier.push_back(out ? 1 : 0);
    }
    return tv;
}

// CPU time of the calling thread: timing printouts stay meaningful on a
// loaded build machine where wall time mostly measures the other jobs.
inline double threadCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace slam::test
