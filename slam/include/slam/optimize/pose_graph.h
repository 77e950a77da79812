#pragma once
// Sim(3) pose-graph (essential graph) optimisation for monocular loop
// closing: corrects rotation, translation and scale drift of the keyframes
// along the loop (Mur-Artal et al. 2017, section VI; Strasdat et al. 2010).
// Ceres, one thread, deterministic. Reentrant.

#include <vector>

#include "slam/geometry/se3.h"

namespace slam {

struct PoseGraphNode {
    Sim3 Scw;  // world -> camera similarity
    bool fixed;
};

struct PoseGraphEdge {
    int i, j;
    Sim3 Sji;  // measured: S_jw * S_iw^-1
    double weight = 1;
};

// Minimises, over the non-fixed nodes, sum weight * |r|^2 with the 7-vector
// r = [2 vec(q_e); t_e; log s_e] of the error E = Sji * Siw * Sjw^-1 (the
// identity for a consistent edge): an equivalent of the Sim(3) log without
// its coupling of translation and rotation. Nodes with no edge are left as
// they are. An edge with an index out of range, i == j, or a non-positive
// weight is a programming error: std::invalid_argument naming it.
void optimizePoseGraph(std::vector<PoseGraphNode>& nodes, const std::vector<PoseGraphEdge>& edges,
                       int iterations = 20);

}  // namespace slam
