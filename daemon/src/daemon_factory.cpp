#include "daemon_factory.h"

#include "battery_model.h"
#include "device_layer.h"
#include "libcamera_source.h"
#include "passthrough_backend.h"
#include "replay_source.h"
#include "sequence_adapter.h"
#include "sysfs_battery.h"
#include "v4l2_source.h"

namespace slamd {

kpn::Result<std::unique_ptr<SlamBackend>> makeBackend(const DaemonConfig& config) {
    if (config.daemon.backend == "null")
        return std::unique_ptr<SlamBackend>(std::make_unique<PassthroughBackend>(config.daemon.passthroughWorkMs));
    // The KPN SLAM pipeline implements SlamBackend once it lands (issue #5).
    return kpn::Error("daemon.backend = " + config.daemon.backend +
                      ": the KPN SLAM backend is not part of this build yet; use backend = null");
}

kpn::Result<std::unique_ptr<FrameSource>> makeSource(const DaemonConfig& config) {
    if (config.source == "v4l2")
        return std::unique_ptr<FrameSource>(
            std::make_unique<V4l2Source>(config.v4l2, std::make_unique<SystemDeviceLayer>()));
    if (config.source == "libcamera")
        return std::unique_ptr<FrameSource>(std::make_unique<LibcameraSource>(config.libcamera));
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
