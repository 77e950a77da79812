// Fuzz target: the readers of a sequence's text files. The first byte picks
// the reader, the rest is the file: 0 an ASL sensor.yaml
// (readAslCameraSensor), 1 ORB-SLAM2 settings (readOrbSlamSettings), 2 an
// ASL ground-truth CSV (readAslGroundTruth), 3 a TUM
// trajectory (readTumTrajectory, then readReferenceTrajectory). Oracle: an
// error naming the file, or values that are usable: a calibration the camera
// model accepts or refuses with an error, trajectories of finite poses with
// increasing stamps.

#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/io/asl_sensor.h"
#include "slam/io/orbslam_settings.h"
#include "slam/io/tum_trajectory.h"

namespace {

void checkTrajectory(const slam::Trajectory& t) {
    for (size_t i = 0; i < t.size(); ++i) {
        FUZZ_CHECK(std::isfinite(t[i].timestamp), "a stamp that is not finite");
        FUZZ_CHECK(t[i].Twc.translation().allFinite() && t[i].Twc.rotation().coeffs().allFinite(),
                   "a pose that is not finite");
        if (i > 0) FUZZ_CHECK(t[i].timestamp > t[i - 1].timestamp, "stamps that do not increase");
    }
}

void checkCamera(const slam::CameraIntrinsics& in) {
    auto camera = slam::PinholeCamera::create(in);
    if (camera) (void)camera->undistortedBounds();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    static const char* const kExtension[] = {".yaml", ".yaml", ".csv", ".txt"};
    const int reader = data[0] % 4;
    const InputFile file(data + 1, size - 1, kExtension[reader]);
    const std::string& path = file.path();
    switch (reader) {
        case 0: {
            auto s = slam::readAslCameraSensor(path);
            if (!refusedNaming(s, path)) checkCamera(s->camera);
            break;
        }
        case 1: {
            auto s = slam::readOrbSlamSettings(path, std::nullopt);
            if (!refusedNaming(s, path)) checkCamera(s->camera);
            break;
        }
        case 2: {
            auto t = slam::readAslGroundTruth(path);
            if (!refusedNaming(t, path)) checkTrajectory(*t);
            break;
        }
        default: {
            auto t = slam::readTumTrajectory(path);
            if (!refusedNaming(t, path)) checkTrajectory(*t);
            auto r = slam::readReferenceTrajectory(path);
            if (!refusedNaming(r, path)) checkTrajectory(*r);
            break;
        }
    }
    return 0;
}
