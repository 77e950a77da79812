#pragma once
// Bundle adjustment of keyframe poses and map points (local BA in mapping,
// global BA after a loop, with the same code). Ceres, Schur complement with
// the points eliminated first, one thread: for a given input and no
// cancellation the result is bit-identical run to run. Reentrant.

#include <atomic>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

struct BAPose {
    SE3 Tcw;
    bool fixed;  // fixed poses fix the gauge (and hold covisible-but-not-local keyframes)
};

struct BAPoint {
    Eigen::Vector3d Xw;
    bool fixed = false;
};

struct BAObservation {
    int pose, point;     // indices into the poses / points vectors
    Eigen::Vector2d uv;  // undistorted keypoint, pixels
    double invSigma2;
};

// How the reduced camera system (points eliminated) is solved. Auto takes
// the dense Cholesky up to kBADenseSchurMaxPoses free poses and SuiteSparse
// beyond; bench_bundle_adjust measures where the crossover lies.
enum class BALinearSolver { Auto, DenseSchur, SparseSchur };
inline constexpr int kBADenseSchurMaxPoses = 160;

struct BAOptions {
    int iterations = 5;         // first pass, robust
    int refineIterations = 10;  // second pass, outliers removed, no kernel
    bool robust = true;
    double huberChi2 = 5.991;  // Huber delta^2 and the outlier threshold
    bool removeOutliers = true;
    BALinearSolver linearSolver = BALinearSolver::Auto;
    // With a single fixed pose (and no fixed point) the scale of a monocular
    // problem is a gauge freedom: scaling every free camera centre and point
    // about the fixed centre leaves every residual unchanged. Ceres's
    // Levenberg-Marquardt damps by the Hessian's diagonal, not isotropically
    // as g2o does, so its steps wander along that direction (measured on
    // KITTI-200 with 20 + 40 iterations: the map shrank 6x in its first
    // keyframes and tracking was lost). When set, the solution is scaled
    // back about the fixed centre so that the free centres' mean squared
    // distance from it is what it was: the same cost, no drift of scale
    // from the solver.
    bool holdGaugeScale = true;
    // Checked after every iteration: when it becomes true the adjustment
    // stops, keeping the last accepted step, and skips the second pass.
    // nullptr (the default) never aborts, which the deterministic KPN
    // pipeline relies on.
    const std::atomic<bool>* cancel = nullptr;
};

struct BAResult {
    std::vector<char> outlierObservation;  // per observation, after the final pass
    double initialCost = 0.0;              // Ceres cost (0.5 sum rho(chi2)) at the start
    double finalCost = 0.0;  // Ceres cost at the end of the last pass (inliers only after a refine)
    int iterations = 0;      // over both passes
    double gaugeScale = 1.0;  // the factor holdGaugeScale applied (1: none)
    bool aborted = false;    // stopped by `cancel`
};

// Updates the non-fixed poses and points in place. Poses and points that no
// observation refers to are left untouched. An observation with an index out
// of range is a programming error: std::invalid_argument naming it.
BAResult bundleAdjust(std::vector<BAPose>& poses, std::vector<BAPoint>& points,
                      const std::vector<BAObservation>& obs, const Eigen::Matrix3d& K,
                      const BAOptions& options);

// Solver iterations that bundle adjustments in this process have finished
// (monotonic, thread-safe): progress that can be seen while a long one runs,
// such as a global adjustment of a large map that a stop waits for.
uint64_t bundleAdjustIterations();

}  // namespace slam
