#pragma once
// EuRoC MAV / ASL folder layout, monocular cam0:
//   <root>/mav0/cam0/data.csv      "#timestamp [ns],filename" rows
//   <root>/mav0/cam0/data/*.png    8-bit gray images
//   <root>/mav0/cam0/sensor.yaml   intrinsics, distortion, T_BS
//   <root>/mav0/state_groundtruth_estimate0/data.csv   body poses (optional)
// The ground truth is turned into camera poses, T_W_C = T_W_B * T_BS.
// Everything but the pixels is read and checked in open(); images are decoded
// on demand. Thread-safe for concurrent const calls.

#include <memory>
#include <string>
#include <vector>

#include "slam/io/sequence.h"

namespace slam {

class EurocSequence : public Sequence {
public:
    // root: the folder holding mav0/, or the mav0 folder itself. Errors name
    // the offending file (and line, for CSV rows).
    static kpn::Result<std::unique_ptr<EurocSequence>> open(const std::string& root);

    std::string name() const override { return name_; }
    size_t size() const override { return files_.size(); }
    const CameraIntrinsics& camera() const override { return camera_; }
    double timestamp(size_t i) const override { return nanosecondsToSeconds(stampsNs_[i]); }
    int64_t timestampNs(size_t i) const override { return stampsNs_[i]; }
    kpn::Result<cv::Mat> image(size_t i) const override;
    const std::optional<Trajectory>& groundTruth() const override { return groundTruth_; }

    const SE3& bodyToCamera() const { return T_BS_; }  // T_BS: camera -> body
    const std::string& imagePath(size_t i) const { return files_[i]; }

private:
    EurocSequence() = default;

    std::string name_;
    CameraIntrinsics camera_;
    SE3 T_BS_;
    std::vector<int64_t> stampsNs_;
    std::vector<std::string> files_;
    std::optional<Trajectory> groundTruth_;
};

}  // namespace slam
