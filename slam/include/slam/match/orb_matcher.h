#pragma once
// ORB descriptor matching primitives of ORB-SLAM2 (Mur-Artal et al., T-RO
// 2015), on plain arrays: keypoints (undistorted unless said otherwise),
// their N x 32 CV_8U descriptors and a FeatureGrid over the same keypoints.
// The map and frame classes build these arrays and keep the bookkeeping.
//
// All functions are reentrant and deterministic: candidates are visited in
// ascending index order and a tie in distance keeps the lower index.
// Inconsistent inputs (descriptor rows != keypoints, wrong descriptor type,
// mask sizes) are programming errors: they are logged and give no matches.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/feature/feature_grid.h"
#include "slam/match/match_thresholds.h"

namespace slam {

// Monocular initialisation: each level-0 feature of frame 1 is searched among
// the level-0 features of frame 2 inside a square window of half-size
// windowSize around prevMatched[i1] (its position predicted in frame 2, first
// the frame-1 position itself). Accepted when the best distance is <= TH_LOW
// and below nnRatio times the second best; frame-2 features stay one-to-one
// (a closer frame-1 feature takes a frame-2 feature over); with
// checkOrientation the rotation histogram removes inconsistent matches.
// Out: matches12[i1] = i2 or -1 (resized to kps1), prevMatched[i1] = the
// matched frame-2 position (prevMatched must have kps1.size() entries).
// Returns the number of matches.
int searchForInitialization(const std::vector<cv::KeyPoint>& kps1, const cv::Mat& desc1,
                            const std::vector<cv::KeyPoint>& kps2, const cv::Mat& desc2,
                            const FeatureGrid& grid2, std::vector<cv::Point2f>& prevMatched,
                            std::vector<int>& matches12, float nnRatio = 0.9f,
                            bool checkOrientation = true, int windowSize = 100);

// A map point projected into a frame.
struct ProjectionQuery {
    Eigen::Vector2f uv;                   // undistorted pixel
    int predictedLevel = 0;               // pyramid level predicted from the distance
    float radius = 0;                     // window half-size, before level scaling
    const uint8_t* descriptor = nullptr;  // 32 bytes (borrowed); nullptr: query skipped
};

// Tracking against the local map: for each query, in order, the features at
// levels predictedLevel-1..predictedLevel+1 inside the window of half-size
// radius * (*levelScale)[predictedLevel] (radius itself when levelScale is
// null). The best one is taken when its distance is <= thHigh and, if the
// second best lies on the same level, below nnRatio times it. Features with
// alreadyMatched[i] != 0 (empty vector: none) and features taken by an earlier
// query of this call are skipped. Out: matchOfQuery[q] = feature or -1
// (resized to queries). Returns the number of new matches.
int searchByProjection(const std::vector<ProjectionQuery>& queries,
                       const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                       const FeatureGrid& grid, const std::vector<char>& alreadyMatched,
                       std::vector<int>& matchOfQuery, float nnRatio, int thHigh = TH_HIGH,
                       const std::vector<float>* levelScale = nullptr);

// A map point seen in the previous frame, projected into the current one
// with the motion model.
struct TrackedQuery {
    Eigen::Vector2f uv;                   // undistorted pixel in the current frame
    int octave = 0;                       // of the previous frame's keypoint
    float angle = 0;                      // of the previous frame's keypoint, degrees
    float radius = 0;                     // window half-size, before level scaling
    const uint8_t* descriptor = nullptr;  // 32 bytes (borrowed); nullptr: query skipped
};

// Frame-to-frame tracking with the motion model (ORB-SLAM2's
// SearchByProjection(Frame, Frame)): for each query the features at levels
// octave-1..octave+1 inside radius * (*levelScale)[octave]; the best with
// distance <= thHigh is taken (no ratio test: the window is small). Skips
// already matched / taken features as searchByProjection. With
// checkOrientation, matches whose angle change (query angle - feature angle)
// falls outside the main rotation bins are dropped again.
// Out: matchOfQuery[q] = feature or -1. Returns the number of matches kept.
int searchByProjectionWithRotation(const std::vector<TrackedQuery>& queries,
                                   const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                                   const FeatureGrid& grid, const std::vector<char>& alreadyMatched,
                                   std::vector<int>& matchOfQuery, int thHigh = TH_HIGH,
                                   bool checkOrientation = true,
                                   const std::vector<float>* levelScale = nullptr);

struct TriangulationSearchParams {
    bool checkOrientation = true;
    int thLow = TH_LOW;
    // Ratio best / second best among the candidates on the epipolar band.
    // ORB-SLAM2 needs none because BoW nodes pre-filter the candidates; a
    // search along the whole line meets more look-alikes, so it is on by
    // default. 1 disables it.
    float nnRatio = 0.9f;
    // View-2 features whose squared distance to the epipole is below this
    // times their level's scale factor are skipped (ORB-SLAM2's monocular
    // rule: near the epipole the rays are nearly parallel).
    float epipoleExclusion2 = 100.0f;
};

// New map points between two keyframes: for each feature i1 of view 1 with
// skip1[i1] == 0 (it has no map point yet), in ascending order, the view-2
// features with skip2 == 0, not taken by an earlier i1, whose squared
// distance to the epipolar line F12^T x1 is below 3.84 * levelSigma2[octave]
// and whose descriptor distance is <= thLow; the closest wins.
// F12 maps view-2 points to lines in view 1: x1^T F12 x2 = 0 (undistorted
// pixels). Candidates come from grid2 along the epipolar line, or, when
// candidates is given, from (*candidates)[i1] (e.g. a BoW node). An empty
// skip vector means nothing is skipped. scaleFactors / levelSigma2: per
// level of view 2. Out: pairs (i1, i2), ascending in i1. Returns its size.
int searchForTriangulation(const std::vector<cv::KeyPoint>& kps1, const cv::Mat& desc1,
                           const std::vector<char>& skip1, const std::vector<cv::KeyPoint>& kps2,
                           const cv::Mat& desc2, const std::vector<char>& skip2,
                           const FeatureGrid& grid2, const Eigen::Matrix3d& F12,
                           const std::vector<float>& scaleFactors,
                           const std::vector<float>& levelSigma2,
                           std::vector<std::pair<size_t, size_t>>& pairs,
                           const TriangulationSearchParams& params = {},
                           const std::vector<std::vector<size_t>>* candidates = nullptr);

struct FuseMatch {
    int index = -1;     // keyframe feature, -1 if none qualifies
    int distance = -1;  // its descriptor distance, -1 if none
};

// Map point fusion: for each query (a map point projected into a keyframe),
// the keyframe features at levels predictedLevel-1..predictedLevel inside
// radius * (*levelScale)[predictedLevel] whose reprojection error passes
// e^2 * invLevelSigma2[octave] <= chi2 (5.99: chi-square, 2 dof, 95 %); the
// closest descriptor with distance <= thLow. Not one-to-one: the caller
// decides whether to replace or add. Returns one FuseMatch per query.
std::vector<FuseMatch> fuse(const std::vector<ProjectionQuery>& queries,
                            const std::vector<cv::KeyPoint>& kps, const cv::Mat& desc,
                            const FeatureGrid& grid, const std::vector<float>& invLevelSigma2,
                            const std::vector<float>* levelScale = nullptr, int thLow = TH_LOW,
                            float chi2 = 5.99f);

}  // namespace slam
