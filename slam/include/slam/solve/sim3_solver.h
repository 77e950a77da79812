#pragma once
// Similarity between two keyframes from their matched map points, for loop
// detection (Mur-Artal et al. 2017, loop closing): closed-form alignment of
// 3D-3D correspondences (Horn 1987 / Umeyama 1991) inside RANSAC, an
// inlier being a match that reprojects well in BOTH images. Fixed scale
// (stereo/RGB-D) is an option. Sim3Solver is a single-thread object (not
// thread-safe); the free functions are reentrant.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

// S12 with P1[i] ~ S12 * P2[i] in the least-squares sense. nullopt for fewer
// than 3 points, mismatched sizes or (nearly) collinear points, where the
// rotation is not determined.
std::optional<Sim3> alignSim3(const std::vector<Eigen::Vector3d>& P1,
                              const std::vector<Eigen::Vector3d>& P2, bool fixScale);

// One matched map point: its coordinates in camera 1 and camera 2 (each
// keyframe's own estimate), the observing keypoints (undistorted pixels) and
// the keypoints' level variances (sigma^2 of the pyramid level).
struct Sim3Correspondence {
    Eigen::Vector3d X1, X2;
    Eigen::Vector2d uv1, uv2;
    double sigma2_1 = 1.0, sigma2_2 = 1.0;
};

struct Sim3SolverParams {
    double probability = 0.99;  // for the adaptive iteration bound
    int minInliers = 20;
    int maxIterations = 300;
    bool fixScale = false;
    double chi2 = 9.210;  // 99 % for 2 dof, on the error over sigma^2, each image
    uint64_t seed = 0;
};

struct Sim3Estimate {
    Sim3 S12;
    std::vector<char> inliers;  // per correspondence
    int nInliers = 0;
};

class Sim3Solver {
public:
    Sim3Solver(std::vector<Sim3Correspondence> matches, const Eigen::Matrix3d& K1,
               const Eigen::Matrix3d& K2, const Sim3SolverParams& params);

    // Runs up to `n` more RANSAC iterations (loop closing interleaves several
    // candidates a few iterations at a time). Returns the best estimate so far
    // once it has at least minInliers inliers.
    std::optional<Sim3Estimate> iterate(int n);
    // No iterations left: the adaptive bound or maxIterations is reached, or
    // there are too few matches to ever reach minInliers.
    bool exhausted() const { return iterations_ >= bound_; }

    // Inlier test of one correspondence under S12 (both reprojections).
    bool isInlier(const Sim3& S12, const Sim3Correspondence& m) const;

private:
    Sim3Estimate score(const Sim3& S12) const;

    std::vector<Sim3Correspondence> matches_;
    Eigen::Matrix3d K1_, K2_;
    Sim3SolverParams params_;
    std::mt19937_64 rng_;
    int iterations_ = 0;
    int bound_ = 0;
    std::optional<Sim3Estimate> best_;
};

// Convenience: a fresh solver run until exhausted.
std::optional<Sim3Estimate> solveSim3Ransac(const std::vector<Sim3Correspondence>& matches,
                                            const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2,
                                            const Sim3SolverParams& params);

}  // namespace slam
