#pragma once
// Global bundle adjustment after a loop closure (ORB-SLAM2's last step of
// loop correction): every keyframe and map point refined together, the first
// keyframe held fixed, so that the essential graph's pose-only correction is
// followed by a correction of the structure too.
//
// Like the local adjustments it is a BaJob: copied out of the map right
// after the loop correction, solved anywhere (a LocalMapping replica in the
// network, inline in the sequential baseline) and applied at a defined later
// frame, so tracking goes on meanwhile and the result does not depend on
// timing. The map has grown by then: keyframes created after the copy are
// moved with their spanning-tree parent's correction, and points the job did
// not hold with their reference keyframe's (ORB-SLAM2's merge rule).

#include <cstdint>

#include "slam/data/map.h"
#include "slam/data/scale_levels.h"
#include "slam/module/local_mapping.h"

namespace slam {

struct GlobalBaParams {
    bool enabled = true;
    int iterations = 10;  // ORB-SLAM2's, Huber kernel
    // Then, as in a local adjustment, the observations still beyond the
    // chi-square bound are dropped (and erased from the map by the merge)
    // and the rest refined without the kernel; ORB-SLAM2's global
    // adjustment stops after its first pass. A loop's fusion can link
    // points across the loop wrongly, and the kernel alone still fits them:
    // measured on room_loop (scene seed 1, coarse-level keypoints placed at
    // their pixels' centres, orb_extractor.cpp), the pose graph left ATE
    // 0.0057 m and one pass took it to 0.0139 m at a lower cost (converged:
    // 20 or 50 iterations give 0.0142 m); with the second pass 0.0057 m, 5
    // observations erased. Where one pass went well it costs little: scene
    // seeds 2 and 3 0.0049 and 0.0042 against 0.0047 and 0.0042 m; with
    // ORB-SLAM2's keypoint positions, seeds 1-3 0.0065, 0.0047 and 0.0045
    // against 0.0060, 0.0046 and 0.0044 m.
    int refineIterations = 10;
};

// The job for the map as it is now; `keyFrameId` names the loop's current
// keyframe. Empty (no poses) when the map has fewer than two good keyframes.
BaJob makeGlobalBaJob(const Map& map, const ScaleLevels& levels, uint64_t keyFrameId, uint64_t applyAtFrame,
                      const GlobalBaParams& params);

// Frames from a loop's frame to the merge of its global adjustment: at
// least `minFrames`, and as many as a camera at `fps` gives while a solver
// gets through `observationsPerSecond` of the job's observations (0: the
// fixed lag alone). A function of the map, not of the machine, so the
// result stays deterministic while the lag grows with the work.
uint64_t globalBaLagFrames(size_t observations, double fps, int minFrames, double observationsPerSecond);

struct GlobalBaMerge {
    int adjustedKeyFrames = 0;   // given the solution's pose
    int propagatedKeyFrames = 0; // created after the copy, moved with their parent
    int adjustedPoints = 0;
    int propagatedPoints = 0;    // moved with their reference keyframe
    int outliers = 0;            // observations erased from the map
};

// Merges the solution into the map as it is at the due frame.
GlobalBaMerge applyGlobalBa(Map& map, const ScaleLevels& levels, const BaJob& job, const BaSolution& sol);

}  // namespace slam
