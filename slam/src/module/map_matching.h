#pragma once
// Map-level matching: projection of map points into frames and keyframes,
// fusion of duplicates, and the epipolar search for triangulation. Built on
// the feature grid and descriptor distance of slam/match. Deterministic:
// candidates are visited in index order and ties keep the lowest index.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slam/data/frame.h"
#include "slam/data/keyframe.h"
#include "slam/match/rotation_histogram.h"
#include "slam/vocab/feature_vector.h"

namespace slam::matching {

constexpr int kThHigh = 100;
constexpr int kThLow = 50;

// Local-map search: points already projected by Frame::isInFrustum.
int searchLocalPoints(Frame& frame, const std::vector<MapPointPtr>& points, double th, float nnRatio);

// Motion-model tracking: the last frame's points projected with the frame's
// current pose estimate, searched in a window of th * scale.
int searchFromLastFrame(Frame& frame, const Frame& last, double th);

// Reference-keyframe or relocalisation search: the keyframe's points
// projected with the frame's pose estimate.
int searchFromKeyFrame(Frame& frame, const KeyFrame& kf, double th, int maxDistance);

// Fuses `points` into `kf`: a point lands on an unassigned feature or replaces
// the weaker of two duplicates. Returns the number fused.
int fuse(const KeyFramePtr& kf, const std::vector<MapPointPtr>& points, double th);

// Pairs (idx1, idx2) of features without map points satisfying the epipolar
// constraint x2^T F21 x1 = 0 (slam/match's grid search along the line).
// With both keyframes' feature vectors, only features under the same
// vocabulary node are compared (ORB-SLAM2's SearchForTriangulation; see
// LocalMappingParams::bowTriangulation for what it costs in accuracy).
std::vector<std::pair<int, int>> searchForTriangulation(const KeyFrame& kf1, const KeyFrame& kf2,
                                                        const Eigen::Matrix3d& F21,
                                                        const FeatureVector* fv1 = nullptr,
                                                        const FeatureVector* fv2 = nullptr);

// Brute-force matching of frame descriptors against the keyframe's map points
// (relocalisation without a vocabulary); returns matches (frame idx -> point).
int matchFrameToKeyFrame(const Frame& frame, const KeyFrame& kf, float ratio,
                         std::vector<MapPointPtr>& matches);

using slam::RotationHistogram;  // slam/match/rotation_histogram.h

}  // namespace slam::matching
