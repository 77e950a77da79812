#pragma once
// Linear two-view triangulation and the checks every caller applies to its
// result (parallax, depth, reprojection). Pure functions on plain Eigen data,
// reentrant.

#include <optional>

#include <Eigen/Core>

#include "slam/geometry/se3.h"

namespace slam {

using ProjectionMatrix = Eigen::Matrix<double, 3, 4>;

// P = K [R | t] for a pose Tcw. Pass K = identity for normalised coordinates.
ProjectionMatrix projectionMatrix(const Eigen::Matrix3d& K, const SE3& Tcw);

// DLT: the null vector (SVD) of the 4x4 system x cross (P X) = 0 built from
// both views. x1, x2 are in the coordinates P1, P2 map into (pixels when the
// P include K, normalised when they do not). Returns nullopt for points at
// infinity (homogeneous w ~ 0) or non-finite solutions.
std::optional<Eigen::Vector3d> triangulateLinear(const ProjectionMatrix& P1,
                                                 const ProjectionMatrix& P2,
                                                 const Eigen::Vector2d& x1,
                                                 const Eigen::Vector2d& x2);

// Cosine of the angle at X between the rays to the camera centres c1, c2.
// 1 means no parallax.
double parallaxCosine(const Eigen::Vector3d& X, const Eigen::Vector3d& c1,
                      const Eigen::Vector3d& c2);

// Squared pixel distance between the projection of the camera-frame point Xc
// and the observation uv. Infinite when Xc is not in front of the camera.
double reprojectionError2(const Eigen::Vector3d& Xc, const Eigen::Vector2d& uv,
                          const Eigen::Matrix3d& K);

// True when Xc lies in front of the camera and reprojects within
// sqrt(chi2 * sigma2) pixels of uv (chi2 = 5.991: 95 % for 2 dof).
bool reprojectionConsistent(const Eigen::Vector3d& Xc, const Eigen::Vector2d& uv,
                            const Eigen::Matrix3d& K, double sigma2, double chi2 = 5.991);

}  // namespace slam
