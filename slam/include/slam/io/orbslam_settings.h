#pragma once
// ORB-SLAM2 settings files, read as they are ("%YAML:1.0", flat keys such as
// Camera.fx and ORBextractor.nFeatures; yaml-cpp parses them).
// Read: Camera.fx fy cx cy k1 k2 p1 p2 [k3] fps [width height RGB] and
// ORBextractor.nFeatures scaleFactor nLevels iniThFAST minThFAST. Keys of
// other sections (Viewer.*, ThDepth, ...) are left to their owners; an
// unknown Camera.* or ORBextractor.* key is an error (a typo would otherwise
// silently keep a default). Errors name the file and the key.

#include <optional>
#include <string>

#include "kpn/result.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/feature/orb_params.h"

namespace slam {

struct OrbSlamSettings {
    CameraIntrinsics camera;
    OrbParams orb;
    bool rgb = true;  // Camera.RGB: colour order of colour input (unused for gray)
};

// `sequenceCamera` supplies width and height where the file has no
// Camera.width / Camera.height (ORB-SLAM2's own files do not).
kpn::Result<OrbSlamSettings> readOrbSlamSettings(
    const std::string& path, const std::optional<CameraIntrinsics>& sequenceCamera = std::nullopt);

}  // namespace slam
