#pragma once
// Builds the configured backend, frame source and battery source.

#include <memory>

#include "battery_source.h"
#include "daemon_config.h"
#include "frame_source.h"
#include "kpn/result.h"
#include "slam_backend.h"

namespace slamd {

kpn::Result<std::unique_ptr<SlamBackend>> makeBackend(const DaemonConfig& config);
kpn::Result<std::unique_ptr<FrameSource>> makeSource(const DaemonConfig& config);
std::unique_ptr<BatterySource> makeBattery(const DaemonConfig& config);

}  // namespace slamd
