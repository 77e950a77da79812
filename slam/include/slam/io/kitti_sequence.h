#pragma once
// KITTI odometry layout, left gray camera:
//   <dataset>/sequences/XX/image_0/000000.png ...
//   <dataset>/sequences/XX/times.txt    one time in seconds per frame
//   <dataset>/sequences/XX/calib.txt    "P0: 12 numbers" (3x4 row-major)
//   <dataset>/poses/XX.txt              optional, 12 numbers (T_w_cam0) per frame
// Images are rectified, so the camera has no distortion. The size comes from
// the first image. Thread-safe for concurrent const calls.

#include <memory>
#include <string>
#include <vector>

#include "slam/io/sequence.h"

namespace slam {

class KittiSequence : public Sequence {
public:
    // dir: the sequence folder (sequences/XX). Poses are looked up in
    // dir/../../poses/XX.txt and, failing that, dir/poses.txt.
    static kpn::Result<std::unique_ptr<KittiSequence>> open(const std::string& dir);

    std::string name() const override { return name_; }
    size_t size() const override { return files_.size(); }
    const CameraIntrinsics& camera() const override { return camera_; }
    double timestamp(size_t i) const override { return stamps_[i]; }
    kpn::Result<cv::Mat> image(size_t i) const override;
    const std::optional<Trajectory>& groundTruth() const override { return groundTruth_; }

private:
    KittiSequence() = default;

    std::string name_;
    CameraIntrinsics camera_;
    std::vector<double> stamps_;
    std::vector<std::string> files_;
    std::optional<Trajectory> groundTruth_;
};

}  // namespace slam
