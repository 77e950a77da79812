#pragma once
// A monocular image sequence with its calibration and, where known, the
// ground-truth trajectory of the camera. Implementations: EuRoC/ASL folders,
// KITTI odometry folders and rendered synthetic scenes; openSequence() picks
// one from a path. All const members are safe to call from several threads
// at once (readers decode on demand and keep no mutable state).

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "kpn/result.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/io/trajectory.h"

namespace slam {

class Sequence {
public:
    virtual ~Sequence() = default;

    virtual std::string name() const = 0;
    virtual size_t size() const = 0;
    virtual const CameraIntrinsics& camera() const = 0;

    // Capture time of frame i in seconds; i < size().
    virtual double timestamp(size_t i) const = 0;
    // The same instant in integer nanoseconds, exact where the source stores
    // nanoseconds (ASL data.csv), so that rewriting a sequence keeps its stamps.
    virtual int64_t timestampNs(size_t i) const { return std::llround(timestamp(i) * 1e9); }

    // Frame i as 8-bit gray (CV_8UC1) of camera().width x height. A missing,
    // undecodable or wrongly sized file is an error naming the file.
    virtual kpn::Result<cv::Mat> image(size_t i) const = 0;

    // Ground-truth poses of the CAMERA (Twc, not the IMU body), time-ordered,
    // possibly at a different rate than the images; nullopt when unknown.
    virtual const std::optional<Trajectory>& groundTruth() const = 0;
};

// Recognises an EuRoC/ASL folder (holding mav0/cam0/data.csv, or the mav0
// folder itself), a KITTI odometry sequence folder (image_0/ and times.txt)
// and "synthetic:<scene>[?seed=N&...]" (see synthetic_sequence.h).
kpn::Result<std::unique_ptr<Sequence>> openSequence(const std::string& path);

}  // namespace slam
