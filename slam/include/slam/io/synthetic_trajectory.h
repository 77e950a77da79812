#pragma once
// A smooth, closed, drone-like flight for synthetic scenes: an ellipse at
// about head height, flown counter-clockwise with a gently varying speed, a
// gentle bob in height, and the camera turned partly outward from the flight
// direction (so it sees the walls with sideways parallax), pitched slightly
// down with a little roll. Every term is periodic in the loop phase, so the
// pose after one period equals the start pose. Plain value type.

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

struct LoopParams {
    Eigen::Vector2d centre{5.0, 4.0};         // m, world xy
    double radiusX = 3.2, radiusY = 2.2;      // m
    double height = 1.4, heightBob = 0.2;     // m
    double period = 22.0;                     // s for one loop
    double speedVariation = 0.15;             // relative, of the phase rate
    double yawOffset = -0.87;                 // rad from the flight direction (negative: outward)
    double yawSwing = 0.15;                   // rad, slow swing about that offset
    double pitch = -0.12, pitchSwing = 0.05;  // rad (negative: looking down)
    double rollSwing = 0.04;                  // rad
};

class SyntheticTrajectory {
public:
    explicit SyntheticTrajectory(const LoopParams& params = {}) : p_(params) {}

    const LoopParams& params() const { return p_; }
    // Loop phase (rad) at time t (s); grows by 2 pi each period.
    double phase(double t) const;
    Eigen::Vector3d position(double t) const;
    // Camera -> world at time t; camera axes x right, y down, z forward.
    SE3 Twc(double t) const;

private:
    LoopParams p_;
};

}  // namespace slam
