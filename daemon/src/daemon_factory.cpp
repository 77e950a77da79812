#include "daemon_factory.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "kpn/log.h"

#include "slam/io/orbslam_settings.h"
#include "slam/io/sequence.h"
#include "slam/vocab/vocabulary.h"

#include "battery_model.h"
#include "device_layer.h"
#include "kpn_slam_backend.h"
#include "libcamera_source.h"
#include "reacquiring_source.h"
#include "passthrough_backend.h"
#include "replay_source.h"
#include "sequence_adapter.h"
#include "sysfs_battery.h"
#include "v4l2_source.h"

namespace slamd {

kpn::Result<SlamSetup> slamSetup(const DaemonConfig& config) {
    // Calibrated from daemon.calibration or, for a replay, from the
    // recorded sequence itself.
    SlamSetup setup;
    std::optional<slam::CameraIntrinsics> intrinsics;
    if (config.source == "replay") {
        auto seq = slam::openSequence(config.replayPath);
        if (!seq) return seq.error();
        intrinsics = (*seq)->camera();
    }
    if (!config.daemon.calibration.empty()) {
        auto settings = slam::readOrbSlamSettings(config.daemon.calibration, intrinsics);
        if (!settings) return settings.error();
        intrinsics = settings->camera;
        setup.slam.orb = settings->orb;
    }
    if (!intrinsics)
        return kpn::Error("daemon.calibration is empty, and source = " + config.source +
                          " has no calibration of its own: set it to the camera's settings in ORB-SLAM2's "
                          "YAML format (Camera.fx, ..., ORBextractor.*; /etc/kpnslam/camera/euroc.yaml is one "
                          "to start from), or daemon.backend = null to run the camera without SLAM");
    setup.intrinsics = *intrinsics;
    slam::setCameraRate(setup.slam.tracking, intrinsics->fps);
    setup.slam.tracking.refRatio = static_cast<float>(config.daemon.refRatio);
    setup.slam.maxKeyFrames = static_cast<size_t>(config.daemon.maxKeyFrames);
    return setup;
}

kpn::Result<std::string> mapToLoad(const DaemonConfig& config) {
    namespace fs = std::filesystem;
    const DaemonSection& d = config.daemon;
    if (d.loadMap.empty()) return std::string{};
    fs::path p(d.loadMap);
    if (p.is_relative()) p = fs::path(d.stateDir) / p;
    const std::string path = p.lexically_normal().string();
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) {
        if (d.loadMapMissing == "empty") {
            KPN_LOG_INFO("factory") << "daemon.load_map: " << path << " does not exist (yet): starting with an empty map";
            return std::string{};
        }
        return kpn::Error("daemon.load_map: " + path +
                          " does not exist (daemon.load_map_missing = empty starts with an empty map instead)");
    }
    if (ec) return kpn::Error("daemon.load_map: " + path + ": " + ec.message());
    if (st.type() != fs::file_type::regular) return kpn::Error("daemon.load_map: " + path + " is not a regular file");
    return path;
}

kpn::Result<std::unique_ptr<SlamBackend>> makeBackend(const DaemonConfig& config) {
    if (config.daemon.backend == "null") {
        if (!config.daemon.loadMap.empty())
            KPN_LOG_WARN("factory") << "daemon.load_map is ignored: backend = null keeps no map";
        if (config.daemon.mapMode != "build")
            KPN_LOG_WARN("factory") << "daemon.map_mode is ignored: backend = null keeps no map";
        return std::unique_ptr<SlamBackend>(std::make_unique<PassthroughBackend>(config.daemon.passthroughWorkMs));
    }
    auto map = mapToLoad(config);
    if (!map) return map.error();
    auto setup = slamSetup(config);
    if (!setup) return setup.error();
    auto camera = slam::PinholeCamera::create(setup->intrinsics);
    if (!camera) return kpn::Error("daemon.calibration: " + camera.error().message);
    std::shared_ptr<const slam::Vocabulary> vocabulary;
    if (config.daemon.vocabulary != "none") {
        const std::string path =
            config.daemon.vocabulary.empty() ? slam::defaultVocabularyPath() : config.daemon.vocabulary;
        auto v = slam::Vocabulary::load(path);
        if (!v) return kpn::Error("daemon.vocabulary: " + v.error().message);
        vocabulary = std::make_shared<const slam::Vocabulary>(std::move(*v));
    }
    auto backend = std::make_unique<KpnSlamBackend>(*camera, setup->slam, vocabulary);
    if (!map->empty())
        if (auto st = backend->loadMap(*map); !st) return kpn::Error("daemon.load_map: " + st.error().message);
    if (config.daemon.mapMode == "localise") {
        if (map->empty())
            return kpn::Error("daemon.map_mode = localise needs a map to localise in, and " +
                              (config.daemon.loadMap.empty()
                                   ? std::string("daemon.load_map is empty")
                                   : "daemon.load_map (" + config.daemon.loadMap + ") does not exist yet") +
                              ": set daemon.load_map to a map an earlier run saved, or map_mode = build");
        if (auto st = backend->setLocalisationOnly(true); !st) return kpn::Error("daemon.map_mode: " + st.error().message);
    }
    return std::unique_ptr<SlamBackend>(std::move(backend));
}

kpn::Result<std::unique_ptr<FrameSource>> makeSource(const DaemonConfig& config) {
    // A camera that vanishes (or is not there yet) is waited for, not fatal.
    if (config.source == "v4l2")
        return std::unique_ptr<FrameSource>(std::make_unique<ReacquiringSource>(
            std::make_unique<V4l2Source>(config.v4l2, std::make_unique<SystemDeviceLayer>()),
            config.v4l2.reopenIntervalMs));
    if (config.source == "libcamera")
        return std::unique_ptr<FrameSource>(std::make_unique<ReacquiringSource>(
            std::make_unique<LibcameraSource>(config.libcamera), config.libcamera.reopenIntervalMs));
    auto seq = openReplaySequence(config.replayPath);
    if (!seq) return seq.error();
    return std::unique_ptr<FrameSource>(std::make_unique<ReplaySource>(std::move(*seq), config.replay));
}

std::unique_ptr<BatterySource> makeBattery(const DaemonConfig& config) {
    if (config.battery.source == "sysfs")
        return std::make_unique<SysfsBattery>(config.battery.sysfsRoot, config.battery.supply);
    return std::make_unique<BatteryModel>(config.battery.model);
}

}  // namespace slamd
