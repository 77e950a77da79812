#pragma once
// Absolute trajectory error, computed exactly as the reference script
// tools/ate.py does: the same association of estimate and ground truth by
// timestamp, the same least-squares alignment (Sim(3) by default, SE(3) on
// request) and the same statistics. Pure functions over plain values.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "kpn/result.h"
#include "slam/geometry/se3.h"
#include "slam/io/trajectory.h"

namespace slam {

struct AteOptions {
    bool withScale = true;         // Sim(3) (monocular); false: SE(3)
    double maxDt = 0.02;           // s; widest ground-truth gap to interpolate across
    double exactTolerance = 1e-3;  // s; a ground-truth sample this close is used as is
    // t_BS of the camera when `groundTruth` holds body poses: compare camera
    // centres p_WB + R_WB * t_BS (ate.py --cam). Leave empty for camera poses.
    std::optional<Eigen::Vector3d> sensorOffset;
};

struct AteResult {
    size_t estimated = 0;                            // poses in the estimate
    size_t matched = 0;                              // of those, associated with ground truth
    double rmse = 0, mean = 0, median = 0, max = 0;  // m, after alignment
    double span = 0;                                 // s, last minus first matched stamp
    double pathLength = 0;                           // m, ground-truth path over the matched stamps
    Sim3 alignment;  // maps the estimate's world into the ground truth's
    // Frames with ground truth, and those the estimate has a pose for.
    size_t referenceFrames = 0, coveredFrames = 0;
    double coverage = 0;  // coveredFrames / referenceFrames

    std::vector<double> times;               // per matched pose
    std::vector<Eigen::Vector3d> aligned;    // alignment * estimated position
    std::vector<Eigen::Vector3d> reference;  // associated ground-truth position
    std::vector<double> errors;              // |aligned - reference|
};

// Least-squares `to ~= S * from` (Umeyama 1991); needs >= 3 points that are
// not all collinear.
kpn::Result<Sim3> alignUmeyama(const std::vector<Eigen::Vector3d>& from,
                               const std::vector<Eigen::Vector3d>& to, bool withScale);

// `frameTimes`: the stamps of the frames to count for coverage (e.g. the
// sequence's images); empty means the ground-truth stamps themselves. A frame
// counts where ground truth can be associated, and is covered where a matched
// estimate lies within exactTolerance of it. Fails with fewer than 3 matches.
kpn::Result<AteResult> computeAte(const Trajectory& estimate, const Trajectory& groundTruth,
                                  const AteOptions& options,
                                  const std::vector<double>& frameTimes = {});

}  // namespace slam
