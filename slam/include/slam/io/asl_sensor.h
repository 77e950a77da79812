#pragma once
// EuRoC/ASL camera sensor.yaml: intrinsics [fu, fv, cu, cv], resolution,
// rate_hz, radial-tangential distortion and the sensor-to-body extrinsic
// T_BS (4x4, row-major 'data'). Also the ASL ground-truth CSV
// (state_groundtruth_estimate0/data.csv: t_ns, p_RS_R xyz, q_RS wxyz, ...).

#include <string>

#include "kpn/result.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/geometry/se3.h"
#include "slam/io/trajectory.h"

namespace slam {

struct AslCameraSensor {
    CameraIntrinsics camera;
    SE3 T_BS;  // camera (sensor) -> body
};

// EuRoC's files begin with "%YAML:1.0" (an OpenCV-ism); yaml-cpp 0.7 takes
// that line as a directive and ignores it, so the files are read as they are.
kpn::Result<AslCameraSensor> readAslCameraSensor(const std::string& path);
kpn::Status writeAslCameraSensor(const std::string& path, const AslCameraSensor& sensor,
                                 const std::string& comment);

// Body poses T_W_B at the CSV's stamps. Rows need >= 8 fields, strictly
// increasing timestamps and non-zero quaternions; errors name file:line.
kpn::Result<Trajectory> readAslGroundTruth(const std::string& path);
// Writes "t_ns,px,py,pz,qw,qx,qy,qz" rows, with enough digits to read back
// the same doubles. Stamps are given in nanoseconds.
kpn::Status writeAslGroundTruth(const std::string& path, const std::vector<int64_t>& stampsNs,
                                const std::vector<SE3>& Twb);

}  // namespace slam
