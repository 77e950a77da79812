#pragma once
// A camera frame in tracking: its features (computed by the per-frame,
// order-independent part of tracking), its map-point associations and pose.
// Owned by one tracking replica at a time; not shared.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/data/map_point.h"
#include "slam/data/scale_levels.h"
#include "slam/feature/feature_grid.h"
#include "slam/geometry/se3.h"

namespace slam {

class PinholeCamera;

// Everything a frame needs that does not depend on any previous frame:
// extracted and undistorted in parallel by the tracking replicas.
struct FrameFeatures {
    std::vector<cv::KeyPoint> keys;    // as detected (distorted image)
    std::vector<cv::KeyPoint> keysUn;  // undistorted pixel coordinates
    cv::Mat descriptors;               // N x 32 CV_8U
    cv::Mat image;                     // the gray image (shared, not copied)
};

class Frame {
public:
    Frame(uint64_t id, double timestamp, const PinholeCamera& camera, const ScaleLevels& levels,
          FrameFeatures features);

    uint64_t id() const { return id_; }
    double timestamp() const { return timestamp_; }
    const PinholeCamera& camera() const { return *camera_; }
    const ScaleLevels& levels() const { return *levels_; }

    int numFeatures() const { return static_cast<int>(features_.keysUn.size()); }
    const std::vector<cv::KeyPoint>& keys() const { return features_.keys; }
    const std::vector<cv::KeyPoint>& keysUn() const { return features_.keysUn; }
    const cv::Mat& descriptors() const { return features_.descriptors; }
    const uint8_t* descriptor(int i) const { return features_.descriptors.ptr<uint8_t>(i); }
    const FeatureGrid& grid() const { return grid_; }

    std::vector<MapPointPtr> mapPoints;
    std::vector<char> outlier;

    bool hasPose() const { return Tcw_.has_value(); }
    const SE3& pose() const { return *Tcw_; }
    void setPose(const SE3& Tcw) { Tcw_ = Tcw; }

    KeyFramePtr referenceKeyFrame;

    // Projects a map point for local-map search; fills mp.track and returns
    // whether it is in the frustum (depth, image bounds, scale range, viewing
    // angle with cos >= viewingCosLimit).
    bool isInFrustum(MapPoint& mp, double viewingCosLimit) const;

    // Lets go of the image (features and grid stay): for frames kept only to
    // be localised later.
    void releaseImage() { features_.image.release(); }

private:
    uint64_t id_;
    double timestamp_;
    const PinholeCamera* camera_;
    const ScaleLevels* levels_;
    FrameFeatures features_;
    FeatureGrid grid_;
    std::optional<SE3> Tcw_;
};

}  // namespace slam
