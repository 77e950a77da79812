#pragma once
// Where `measure` reads the board's power from. Implementations (private to
// power_source.cpp): hwmon (a power1_input-style file in microwatts, e.g. an
// INA2xx), hwmon_vi (current in mA times voltage in mV), command (a shell
// command that prints watts), serial (a device or file that prints CSV lines;
// the newest complete line wins). Bound to one thread.

#include <memory>

#include "dse/dse_config.h"
#include "kpn/result.h"

namespace dse {

class PowerSource {
public:
    virtual ~PowerSource() = default;
    virtual kpn::Result<double> readWatts() = 0;
};

kpn::Result<std::unique_ptr<PowerSource>> makePowerSource(const PowerSourceConfig& config);

}  // namespace dse
