#pragma once
// Battery read from <root>/class/power_supply/<name>/ (root is normally
// /sys). Units as the kernel documents them: energy in uWh, charge in uAh,
// voltage in uV, current in uA, capacity in percent. Remaining energy from
// energy_now, else charge_now * voltage_now, else capacity% * energy_full
// (or charge_full * voltage). Anything unreadable or implausible gives an
// invalid sample whose `problem` names the file and the value.

#include <string>

#include "battery_source.h"

namespace slamd {

class SysfsBattery : public BatterySource {
public:
    SysfsBattery(std::string sysfsRoot, std::string supplyName);
    std::string describe() const override;
    BatterySample sample(double nowS) override;
    void setLoadPower(double, double) override {}

private:
    std::string dir_;
};

}  // namespace slamd
