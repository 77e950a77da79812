#pragma once
// Builds the configured backend, frame source and battery source.

#include <memory>

#include "battery_source.h"
#include "daemon_config.h"
#include "frame_source.h"
#include "kpn/result.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/pipeline/slam_system.h"
#include "slam_backend.h"

namespace slamd {

// What the kpn backend runs with: the camera and the SLAM settings that
// daemon.calibration (or a replay's own calibration), the camera rate and
// daemon.ref_ratio give.
struct SlamSetup {
    slam::CameraIntrinsics intrinsics;
    slam::SlamConfig slam;
};
kpn::Result<SlamSetup> slamSetup(const DaemonConfig& config);

// The map file the kpn backend starts in (daemon.load_map, relative paths
// under daemon.state_dir): empty for an empty map, which is also what an
// absent file gives with daemon.load_map_missing = empty. An absent file is
// an error otherwise. makeBackend() loads it (slam::loadMap checks
// calibration, vocabulary and content), so a map that does not load stops
// slamd at its requirement checks, with --check too.
kpn::Result<std::string> mapToLoad(const DaemonConfig& config);

kpn::Result<std::unique_ptr<SlamBackend>> makeBackend(const DaemonConfig& config);
kpn::Result<std::unique_ptr<FrameSource>> makeSource(const DaemonConfig& config);
std::unique_ptr<BatterySource> makeBattery(const DaemonConfig& config);

}  // namespace slamd
