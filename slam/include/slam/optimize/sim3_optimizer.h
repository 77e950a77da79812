#pragma once
// Refinement of the similarity S12 between two keyframes from their matched
// map points (loop detection, after Sim3Solver): reprojection of camera-2
// points into image 1 through S12 and of camera-1 points into image 2
// through S12^-1, Huber loss, outlier rejection (Mur-Artal et al. 2017).
// The points stay fixed. Ceres, one thread, deterministic. Reentrant.

#include <vector>

#include <Eigen/Core>

#include "slam/geometry/se3.h"
#include "slam/solve/sim3_solver.h"

namespace slam {

struct Sim3OptimizeOptions {
    double chi2 = 10.0;  // Huber delta^2 and the outlier threshold, per image
    bool fixScale = false;
    int iterations = 5;         // first pass
    int refineIterations = 10;  // second pass when outliers were removed (else `iterations`)
    int minInliers = 10;        // below this after the first pass: give up
};

// Correspondences use Sim3Correspondence (sigma2 = level variance). Two
// passes: the first with all matches; then matches with chi2 > options.chi2
// in either image are removed for good and the second pass runs on the
// rest. `outlier` (resized to the matches) reports the final
// classification. Returns the number of inliers; returns 0 and leaves S12
// unchanged when fewer than minInliers survive the first pass.
int optimizeSim3(Sim3& S12, const std::vector<Sim3Correspondence>& matches,
                 const Eigen::Matrix3d& K1, const Eigen::Matrix3d& K2, std::vector<char>& outlier,
                 const Sim3OptimizeOptions& options = {});

}  // namespace slam
