#pragma once
// Synthetic sequences rendered on demand from a SyntheticScene along a
// SyntheticTrajectory, with exact ground truth (the camera poses used to
// render). Named by a spec "<scene>[?key=value&...]":
//   room_loop    600 frames at 20 Hz, 1.36 loops of the room (returns to its
//                start after 440 frames, then flies the first part again)
//   room_short   the first 200 frames of the same flight
// keys: seed=N (textures, box layout; default 1), frames=N, distort=0|1
// (EuRoC cam0 radial-tangential coefficients), noise=SIGMA (gray levels),
// light=AMPLITUDE (slow global gain change, e.g. 0.1), blank=A-B (frames A..B
// inclusive rendered black, for relocalisation tests).
// Deterministic: the same spec gives bit-identical images. Safe to call
// from several threads.

#include <cstdint>
#include <memory>
#include <string>

#include "slam/io/sequence.h"
#include "slam/io/synthetic_renderer.h"
#include "slam/io/synthetic_scene.h"
#include "slam/io/synthetic_trajectory.h"

namespace slam {

struct SyntheticOptions {
    std::string scene = "room_loop";
    uint64_t seed = 1;
    size_t frames = 0;  // 0: the scene's own length
    bool distort = false;
    float noise = 0.0f;                    // gray levels (sigma)
    float light = 0.0f;                    // relative amplitude of the global gain change
    long blankFirst = -1, blankLast = -1;  // inclusive; -1: none
};

// Parses "<scene>[?key=value&...]"; errors name the key and the value.
kpn::Result<SyntheticOptions> parseSyntheticSpec(const std::string& spec);

class SyntheticSequence : public Sequence {
public:
    static kpn::Result<std::unique_ptr<SyntheticSequence>> create(const SyntheticOptions& options);
    static kpn::Result<std::unique_ptr<SyntheticSequence>> open(const std::string& spec);

    // EuRoC cam0-like: 752x480, fx 458.654, fy 457.296, cx 367.215, cy 248.375, 20 Hz.
    static CameraIntrinsics defaultCamera(bool distort);
    // Stamps start at 1e15 ns: large enough to read as nanoseconds in
    // tools/ate.py, small enough that seconds keep sub-nanosecond precision.
    static constexpr int64_t kEpochNs = 1'000'000'000'000'000;

    std::string name() const override { return name_; }
    size_t size() const override { return frames_; }
    const CameraIntrinsics& camera() const override { return camera_; }
    double timestamp(size_t i) const override { return nanosecondsToSeconds(timestampNs(i)); }
    int64_t timestampNs(size_t i) const override;
    kpn::Result<cv::Mat> image(size_t i) const override;
    const std::optional<Trajectory>& groundTruth() const override { return groundTruth_; }

    // Camera -> world of frame i (the ground truth), and the depth map of it.
    SE3 Twc(size_t i) const { return (*groundTruth_)[i].Twc; }
    cv::Mat depth(size_t i) const;
    const SyntheticScene& scene() const { return scene_; }
    const SyntheticOptions& options() const { return options_; }

private:
    SyntheticSequence(const SyntheticOptions& options, SyntheticScene scene,
                      const SyntheticTrajectory& trajectory, size_t frames);

    SyntheticOptions options_;
    std::string name_;
    CameraIntrinsics camera_;
    size_t frames_;
    SyntheticScene scene_;
    SyntheticRenderer renderer_;
    std::optional<Trajectory> groundTruth_;
};

}  // namespace slam
