#pragma once
// Where the governor's energy figure comes from. Implementations: the Linux
// power_supply class in sysfs (SysfsBattery), a model integrating the
// configured motor power plus the active profile's power (BatteryModel); a
// flight-controller source (MAVLink BATTERY_STATUS) fits the same interface.
// Bound to the daemon's event-loop thread.

#include <optional>
#include <string>

namespace slamd {

struct BatterySample {
    bool valid = false;           // false: the fields below are not to be trusted
    double remainingWh = 0.0;     // energy left
    std::optional<double> capacityPercent;
    std::optional<double> voltageV;
    std::optional<double> currentA;
    std::string status;           // "Discharging", "Charging", "Full", "model", ...
    std::string problem;          // why the sample is invalid (empty when valid)
};

class BatterySource {
public:
    virtual ~BatterySource() = default;
    virtual std::string describe() const = 0;
    // Reads the battery at time `nowS` (monotonic seconds).
    virtual BatterySample sample(double nowS) = 0;
    // The power the SLAM computer draws now (the active profile's expected
    // power); sources that measure the battery directly ignore it.
    virtual void setLoadPower(double watts, double nowS) = 0;
};

}  // namespace slamd
